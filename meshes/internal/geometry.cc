#include "meshes/internal/geometry.h"

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace trigrasp::meshes::internal {

// ---- AABB tree ----

namespace {

// (N(n), N(n + 1)) for N(n) the nodes of a subtree over n primitives: 1 for a leaf (n <=
// kLeafSize), else 1 + N(n / 2) + N(n - n / 2). Halving 2^31 primitives reaches leaves after 30
// levels, so the depth limit of AabbTree::Build never applies to an int count. O(log n).
std::pair<int, int> SubtreeNodesPair(int n) {
  auto leaf_or_split_of_five = [](int k) { return k <= AabbTree::kLeafSize ? 1 : 3; };
  if (n <= AabbTree::kLeafSize) return {1, leaf_or_split_of_five(n + 1)};
  const auto [a, b] = SubtreeNodesPair(n / 2);  // N(m), N(m + 1), m = n / 2
  if (n % 2 == 0) return {1 + 2 * a, 1 + a + b};
  return {1 + a + b, 1 + 2 * b};
}

int SubtreeNodes(int count, int /*depth*/) { return SubtreeNodesPair(count).first; }

}  // namespace

AabbTree::AabbTree(const Eigen::AlignedBox3d* boxes, std::size_t count, int threads) {
  if (count == 0) return;
  LargeVector<Item> items(count);
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d c = boxes[i].center();
    items[i] = {{c.x(), c.y(), c.z()}, static_cast<int>(i)};
  }
  const int n = static_cast<int>(count);
  nodes_.resize(SubtreeNodes(n, 0));
  Build(boxes, items, 0, n, 0, 0, std::max(1, threads));
  order_.resize(count);
  for (size_t i = 0; i < items.size(); ++i) order_[i] = items[i].index;
}

void AabbTree::Build(const Eigen::AlignedBox3d* boxes, LargeVector<Item>& items, int begin, int end,
                     int depth, int node, int threads) {
  Node& out = nodes_[node];
  if (end - begin <= kLeafSize || depth >= kMaxDepth - 2) {
    Eigen::AlignedBox3d box;
    for (int i = begin; i < end; ++i) box.extend(boxes[items[i].index]);
    out.box = box;
    out.begin = begin;
    out.end = end;
    return;
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int i = begin; i < end; ++i) {
    const Eigen::Map<const Eigen::Vector3d> c(items[i].centre);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  // The same comparisons as sorting indices by centre: the same permutation.
  std::nth_element(
      items.begin() + begin, items.begin() + mid, items.begin() + end,
      [axis](const Item& a, const Item& b) { return a.centre[axis] < b.centre[axis]; });
  const int left = node + 1;
  const int right = left + SubtreeNodes(mid - begin, depth + 1);
  if (threads > 1) {
    std::thread other(
        [&] { Build(boxes, items, mid, end, depth + 1, right, threads - threads / 2); });
    Build(boxes, items, begin, mid, depth + 1, left, threads / 2);
    other.join();
  } else {
    Build(boxes, items, begin, mid, depth + 1, left, 1);
    Build(boxes, items, mid, end, depth + 1, right, 1);
  }
  Eigen::AlignedBox3d box = nodes_[left].box;
  box.extend(nodes_[right].box);
  out.box = box;
  out.left = left;
  out.right = right;
}

BoxVector TriangleBoxes(const TriangleMesh& mesh) {
  BoxVector boxes(mesh.num_triangles());
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    Eigen::AlignedBox3d b;
    for (int k = 0; k < 3; ++k) b.extend(mesh.vertices.col(mesh.triangles(k, t)));
    boxes[t] = b;
  }
  return boxes;
}

// ---- Closest point on a triangle (Ericson 5.1.5, with the feature reported) ----

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                       TriangleFeature* feature) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) {
    *feature = TriangleFeature::kVertex0;
    return a;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) {
    *feature = TriangleFeature::kVertex1;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    *feature = TriangleFeature::kEdge01;
    const double v = d1 / (d1 - d3);
    return a + v * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) {
    *feature = TriangleFeature::kVertex2;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    *feature = TriangleFeature::kEdge20;
    const double w = d2 / (d2 - d6);
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    *feature = TriangleFeature::kEdge12;
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return b + w * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  if (!std::isfinite(denom)) {  // zero-area triangle: fall back to the nearest vertex
    *feature = TriangleFeature::kVertex0;
    return a;
  }
  *feature = TriangleFeature::kFace;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// ---- Minimum enclosing circle / sphere (Welzl, iterative form) ----

namespace {

std::pair<Eigen::Vector2d, double> Circle2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return {0.5 * (a + b), 0.5 * (a - b).norm()};
}

std::pair<Eigen::Vector2d, double> Circle3(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                           const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double d = 2 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(d) < 1e-300) {  // collinear: the circle on the farthest pair
    auto c1 = Circle2(a, b), c2 = Circle2(a, c), c3 = Circle2(b, c);
    if (c1.second >= c2.second && c1.second >= c3.second) return c1;
    return c2.second >= c3.second ? c2 : c3;
  }
  const double b2 = ab.squaredNorm(), c2 = ac.squaredNorm();
  const Eigen::Vector2d o((ac.y() * b2 - ab.y() * c2) / d, (ab.x() * c2 - ac.x() * b2) / d);
  return {a + o, o.norm()};
}

bool InCircle(const std::pair<Eigen::Vector2d, double>& c, const Eigen::Vector2d& p) {
  return (p - c.first).norm() <= c.second * (1 + 1e-12) + 1e-15;
}

}  // namespace

std::pair<Eigen::Vector2d, double> MinEnclosingCircle(const std::vector<Eigen::Vector2d>& input) {
  if (input.empty()) return {Eigen::Vector2d::Zero(), 0.0};
  std::vector<Eigen::Vector2d> p = input;
  std::mt19937_64 rng(12345);
  std::shuffle(p.begin(), p.end(), rng);
  std::pair<Eigen::Vector2d, double> c{p[0], 0.0};
  for (size_t i = 1; i < p.size(); ++i) {
    if (InCircle(c, p[i])) continue;
    c = {p[i], 0.0};
    for (size_t j = 0; j < i; ++j) {
      if (InCircle(c, p[j])) continue;
      c = Circle2(p[i], p[j]);
      for (size_t k = 0; k < j; ++k) {
        if (!InCircle(c, p[k])) c = Circle3(p[i], p[j], p[k]);
      }
    }
  }
  return c;
}

namespace {

using Ball = std::pair<Eigen::Vector3d, double>;

// Smallest ball with all of `boundary` (1..4 points) on its surface.
Ball BallOnBoundary(const Eigen::Vector3d* q, int n) {
  if (n == 0) return {Eigen::Vector3d::Zero(), -1.0};
  if (n == 1) return {q[0], 0.0};
  if (n == 2) return {0.5 * (q[0] + q[1]), 0.5 * (q[0] - q[1]).norm()};
  if (n == 3) {
    const Eigen::Vector3d a = q[1] - q[0], b = q[2] - q[0];
    const Eigen::Vector3d axb = a.cross(b);
    const double denom = 2 * axb.squaredNorm();
    if (denom < 1e-300) {  // collinear
      Ball best{Eigen::Vector3d::Zero(), -1};
      for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) {
          Ball c{0.5 * (q[i] + q[j]), 0.5 * (q[i] - q[j]).norm()};
          if (c.second > best.second) best = c;
        }
      return best;
    }
    const Eigen::Vector3d o =
        (b.squaredNorm() * axb.cross(a) + a.squaredNorm() * b.cross(axb)) / denom;
    return {q[0] + o, o.norm()};
  }
  // n == 4: circumsphere.
  Eigen::Matrix3d A;
  Eigen::Vector3d rhs;
  for (int i = 0; i < 3; ++i) {
    A.row(i) = (q[i + 1] - q[0]).transpose();
    rhs[i] = 0.5 * (q[i + 1] - q[0]).squaredNorm();
  }
  const double det = A.determinant();
  if (std::abs(det) < 1e-300) return BallOnBoundary(q, 3);
  const Eigen::Vector3d o = A.inverse() * rhs;
  return {q[0] + o, o.norm()};
}

bool InBall(const Ball& b, const Eigen::Vector3d& p) {
  return b.second >= 0 && (p - b.first).norm() <= b.second * (1 + 1e-12) + 1e-15;
}

// Welzl with an explicit boundary set; recursion depth <= 4 in the boundary, loops over points.
Ball Welzl(std::vector<Eigen::Vector3d>& p, int n, Eigen::Vector3d* boundary, int nb) {
  Ball ball = BallOnBoundary(boundary, nb);
  if (nb == 4) return ball;
  for (int i = 0; i < n; ++i) {
    if (InBall(ball, p[i])) continue;
    boundary[nb] = p[i];
    ball = Welzl(p, i, boundary, nb + 1);
    // Move-to-front keeps the expected running time linear.
    std::rotate(p.begin(), p.begin() + i, p.begin() + i + 1);
  }
  return ball;
}

}  // namespace

std::pair<Eigen::Vector3d, double> MinEnclosingSphere(const std::vector<Eigen::Vector3d>& input) {
  if (input.empty()) return {Eigen::Vector3d::Zero(), 0.0};
  std::vector<Eigen::Vector3d> p = input;
  std::mt19937_64 rng(12345);
  std::shuffle(p.begin(), p.end(), rng);
  Eigen::Vector3d boundary[4];
  Ball b = Welzl(p, static_cast<int>(p.size()), boundary, 0);
  // Guard against round-off: grow to include every point exactly.
  double r = b.second;
  for (const auto& q : input) r = std::max(r, (q - b.first).norm());
  return {b.first, r};
}

// ---- 2-D hull and minimum-area rectangle ----

std::vector<Eigen::Vector2d> ConvexHull2d(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

Rectangle2d MinAreaRectangle(const std::vector<Eigen::Vector2d>& hull) {
  Rectangle2d best;
  best.area = std::numeric_limits<double>::infinity();
  const size_t n = hull.size();
  if (n < 3) {
    best.area = 0;
    if (n == 2) best.axis = (hull[1] - hull[0]).normalized();
    return best;
  }
  // For each edge direction, the extents of the projections (O(n) per edge; hulls are small).
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector2d u = hull[(i + 1) % n] - hull[i];
    const double len = u.norm();
    if (len <= 0) continue;
    u /= len;
    const Eigen::Vector2d v(-u.y(), u.x());
    double umin = std::numeric_limits<double>::infinity(), umax = -umin;
    double vmin = umin, vmax = -umin;
    for (const auto& q : hull) {
      const double a = q.dot(u), b = q.dot(v);
      umin = std::min(umin, a);
      umax = std::max(umax, a);
      vmin = std::min(vmin, b);
      vmax = std::max(vmax, b);
    }
    const double area = (umax - umin) * (vmax - vmin);
    if (area < best.area) {
      best.area = area;
      best.axis = u;
    }
  }
  return best;
}

Eigen::Matrix3d FrameFromAxis(const Eigen::Vector3d& z_in) {
  const Eigen::Vector3d z = z_in.normalized();
  int k = 0;
  z.cwiseAbs().minCoeff(&k);
  Eigen::Vector3d x = Eigen::Vector3d::Unit(k) - z[k] * z;
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

// ---- Self-intersections ----

namespace {

// Does segment pq cross the interior of triangle abc (strictly, relative tolerance)?
bool SegmentCrossesTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                            const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
  constexpr double kEps = 1e-9;
  const Eigen::Vector3d dir = q - p;
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = dir.cross(e2);
  const double det = e1.dot(h);
  const double scale = e1.norm() * e2.norm() * dir.norm();
  if (std::abs(det) <= 1e-12 * scale) return false;  // parallel or coplanar: not counted
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = p - a;
  const double u = inv * s.dot(h);
  if (u <= kEps || u >= 1 - kEps) return false;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = inv * dir.dot(qv);
  if (v <= kEps || u + v >= 1 - kEps) return false;
  const double t = inv * e2.dot(qv);
  return t > kEps && t < 1 - kEps;
}

bool TrianglesCross(const TriangleMesh& m, int s, int t) {
  const Eigen::Vector3i A = m.triangles.col(s), B = m.triangles.col(t);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (A[i] == B[j]) return false;  // sharing a vertex index: adjacent, never counted
  auto V = [&](int i) { return m.vertices.col(i); };
  for (int k = 0; k < 3; ++k) {
    if (SegmentCrossesTriangle(V(A[k]), V(A[(k + 1) % 3]), V(B[0]), V(B[1]), V(B[2]))) return true;
    if (SegmentCrossesTriangle(V(B[k]), V(B[(k + 1) % 3]), V(A[0]), V(A[1]), V(A[2]))) return true;
  }
  return false;
}

}  // namespace

long long SelfIntersectionWorkBudget(long long num_triangles) {
  return kSelfIntersectionWorkBase + kSelfIntersectionWorkPerTriangle * num_triangles;
}

namespace {

// Depth-first traversal of node pairs from `stack` (see CountSelfIntersections); false when the
// work reached max_work with pairs left.
bool TraversePairs(const TriangleMesh& mesh, const BoxVector& boxes, const AabbTree& tree,
                   std::vector<std::pair<int, int>>* stack, long long max_work, int* count,
                   long long* work) {
  const auto& nodes = tree.nodes();
  const auto& order = tree.order();
  while (!stack->empty()) {
    if (*work >= max_work) return false;
    auto [a, b] = stack->back();
    stack->pop_back();
    ++*work;
    const auto& na = nodes[a];
    const auto& nb = nodes[b];
    if (!na.box.intersects(nb.box)) continue;
    const bool leaf_a = na.left < 0, leaf_b = nb.left < 0;
    if (leaf_a && leaf_b) {
      for (int i = na.begin; i < na.end; ++i) {
        // Also checked per row: a leaf of coincident triangles (depth limit) may be large.
        if (*work >= max_work) return false;
        const int j0 = a == b ? i + 1 : nb.begin;
        *work += nb.end - j0;
        for (int j = j0; j < nb.end; ++j) {
          const int s = order[i], t = order[j];
          if (!boxes[s].intersects(boxes[t])) continue;
          if (TrianglesCross(mesh, s, t)) ++*count;
        }
      }
    } else if (a == b) {
      stack->emplace_back(na.left, na.left);
      stack->emplace_back(na.right, na.right);
      stack->emplace_back(na.left, na.right);
    } else if (leaf_b || (!leaf_a && na.box.volume() >= nb.box.volume())) {
      stack->emplace_back(na.left, b);
      stack->emplace_back(na.right, b);
    } else {
      stack->emplace_back(a, nb.left);
      stack->emplace_back(a, nb.right);
    }
  }
  return true;
}

SelfIntersectionCount CountCrossings(const TriangleMesh& mesh, const BoxVector& boxes,
                                     const AabbTree& tree, long long max_work, int threads) {
  SelfIntersectionCount result;
  if (tree.empty()) return result;
  // The pairs are independent: with several threads, the traversal is split into subtasks. Every
  // pair is visited once whatever the order, so a traversal that ends under the budget has the
  // same count and work as the single-threaded one; one that reaches it is redone in order (its
  // count is then a lower bound that depends on the order).
  if (threads > 1) {
    std::vector<std::pair<int, int>> tasks = {{0, 0}};
    int count = 0;
    long long work = 0;
    // Split pairs breadth-first (each split is one unit of work, as in the traversal).
    while (!tasks.empty() && tasks.size() < 8 * static_cast<size_t>(threads) && work < max_work) {
      std::vector<std::pair<int, int>> next, one;
      for (const auto& task : tasks) {
        one = {task};
        const auto& na = tree.nodes()[task.first];
        const auto& nb = tree.nodes()[task.second];
        if (na.left < 0 && nb.left < 0) {  // leaf pair: done here
          TraversePairs(mesh, boxes, tree, &one, max_work, &count, &work);
          continue;
        }
        // One step of the traversal: it pops the pair and pushes its children.
        ++work;
        if (!na.box.intersects(nb.box)) continue;
        if (task.first == task.second) {
          next.emplace_back(na.left, na.left);
          next.emplace_back(na.right, na.right);
          next.emplace_back(na.left, na.right);
        } else if (nb.left < 0 || (na.left >= 0 && na.box.volume() >= nb.box.volume())) {
          next.emplace_back(na.left, task.second);
          next.emplace_back(na.right, task.second);
        } else {
          next.emplace_back(task.first, nb.left);
          next.emplace_back(task.first, nb.right);
        }
      }
      tasks = std::move(next);
    }
    std::vector<int> counts(threads, 0);
    std::vector<long long> works(threads, 0);
    std::vector<char> ok(threads, 1);
    std::vector<std::thread> pool;
    for (int k = 0; k < threads; ++k) {
      pool.emplace_back([&, k] {
        std::vector<std::pair<int, int>> stack;
        for (size_t i = k; i < tasks.size(); i += threads) stack.push_back(tasks[i]);
        ok[k] = TraversePairs(mesh, boxes, tree, &stack, max_work, &counts[k], &works[k]);
      });
    }
    for (auto& t : pool) t.join();
    long long total = work;
    for (int k = 0; k < threads; ++k) {
      count += counts[k];
      total += works[k];
      if (!ok[k]) total = max_work;
    }
    if (total < max_work) {
      result.count = count;
      result.work = total;
      return result;
    }
  }
  std::vector<std::pair<int, int>> stack = {{0, 0}};
  result.complete = TraversePairs(mesh, boxes, tree, &stack, max_work, &result.count, &result.work);
  return result;
}

}  // namespace

SelfIntersectionCount CountSelfIntersections(const TriangleMesh& mesh, long long max_work,
                                             int threads, AabbTree* tree) {
  const auto boxes = TriangleBoxes(mesh);
  AabbTree built(boxes, threads);
  const SelfIntersectionCount result = CountCrossings(mesh, boxes, built, max_work, threads);
  if (tree != nullptr) *tree = std::move(built);
  return result;
}

int AvailableThreads() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace trigrasp::meshes::internal

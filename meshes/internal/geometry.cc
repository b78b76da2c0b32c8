#include "meshes/internal/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace trigrasp::meshes::internal {

// ---- AABB tree ----

AabbTree::AabbTree(const std::vector<Eigen::AlignedBox3d>& boxes) {
  if (boxes.empty()) return;
  order_.resize(boxes.size());
  std::iota(order_.begin(), order_.end(), 0);
  std::vector<Eigen::Vector3d> centres(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) centres[i] = boxes[i].center();
  nodes_.reserve(2 * boxes.size() / kLeafSize + 2);
  Build(boxes, centres, 0, static_cast<int>(boxes.size()), 0);
}

int AabbTree::Build(const std::vector<Eigen::AlignedBox3d>& boxes,
                    std::vector<Eigen::Vector3d>& centres, int begin, int end, int depth) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box;
  Eigen::AlignedBox3d centre_box;
  for (int i = begin; i < end; ++i) {
    box.extend(boxes[order_[i]]);
    centre_box.extend(centres[order_[i]]);
  }
  nodes_[index].box = box;
  if (end - begin <= kLeafSize || depth >= kMaxDepth - 2) {
    nodes_[index].begin = begin;
    nodes_[index].end = end;
    return index;
  }
  int axis = 0;
  centre_box.sizes().maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return centres[a][axis] < centres[b][axis]; });
  const int left = Build(boxes, centres, begin, mid, depth + 1);
  const int right = Build(boxes, centres, mid, end, depth + 1);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

std::vector<Eigen::AlignedBox3d> TriangleBoxes(const TriangleMesh& mesh) {
  std::vector<Eigen::AlignedBox3d> boxes(mesh.num_triangles());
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

SelfIntersectionCount CountSelfIntersections(const TriangleMesh& mesh, long long max_work) {
  SelfIntersectionCount result;
  const auto boxes = TriangleBoxes(mesh);
  AabbTree tree(boxes);
  if (tree.empty()) return result;
  const auto& nodes = tree.nodes();
  const auto& order = tree.order();
  int& count = result.count;
  long long& work = result.work;
  std::vector<std::pair<int, int>> stack;
  stack.emplace_back(0, 0);
  while (!stack.empty()) {
    if (work >= max_work) {
      result.complete = false;
      break;
    }
    auto [a, b] = stack.back();
    stack.pop_back();
    ++work;
    const auto& na = nodes[a];
    const auto& nb = nodes[b];
    if (!na.box.intersects(nb.box)) continue;
    const bool leaf_a = na.left < 0, leaf_b = nb.left < 0;
    if (leaf_a && leaf_b) {
      for (int i = na.begin; i < na.end; ++i) {
        // Also checked per row: a leaf of coincident triangles (depth limit) may be large.
        if (work >= max_work) {
          result.complete = false;
          return result;
        }
        const int j0 = a == b ? i + 1 : nb.begin;
        work += nb.end - j0;
        for (int j = j0; j < nb.end; ++j) {
          const int s = order[i], t = order[j];
          if (!boxes[s].intersects(boxes[t])) continue;
          if (TrianglesCross(mesh, s, t)) ++count;
        }
      }
    } else if (a == b) {
      stack.emplace_back(na.left, na.left);
      stack.emplace_back(na.right, na.right);
      stack.emplace_back(na.left, na.right);
    } else if (leaf_b || (!leaf_a && na.box.volume() >= nb.box.volume())) {
      stack.emplace_back(na.left, b);
      stack.emplace_back(na.right, b);
    } else {
      stack.emplace_back(a, nb.left);
      stack.emplace_back(a, nb.right);
    }
  }
  return result;
}

}  // namespace trigrasp::meshes::internal

#include "meshes/signed_distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "math/planes.h"
#include "meshes/internal/edges.h"
#include "meshes/internal/geometry.h"
#include "meshes/internal/mesh_index.h"
#include "meshes/internal/nearest_triangle.h"

namespace trigrasp::meshes {

struct MeshDistanceField::Impl {
  std::shared_ptr<const TriangleMesh> mesh;
  internal::NearestTriangleTree nearest;
  // Edge pseudo-normal of slot s = 3 t + k (edge from corner k to k + 1): the sum of the unit
  // normals of the triangles using the edge, computed when a query needs it: edge_partner[s] is
  // the other slot of a two-triangle edge, -1 for a boundary edge, or -2 - i for the sum
  // many_normals.col(i) of an edge with three or more triangles.
  std::vector<int> edge_partner;
  Eigen::Matrix3Xd many_normals;
  Eigen::Matrix3Xd vertex_normal;  // 3 x V angle-weighted sum
  // Vertices that triangles use, in their own tree (for DeepestVertexInside).
  internal::AabbTree vertex_tree;
  std::vector<int> tree_vertex;  // leaf entry -> mesh vertex index
};

namespace {

// Unit normal of triangle t (zero for a zero-area triangle).
Eigen::Vector3d FaceNormal(const TriangleMesh& mesh, int t) {
  const Eigen::Vector3d p0 = mesh.vertices.col(mesh.triangles(0, t));
  const Eigen::Vector3d p1 = mesh.vertices.col(mesh.triangles(1, t));
  const Eigen::Vector3d p2 = mesh.vertices.col(mesh.triangles(2, t));
  const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

// Sum of the unit normals of the triangles using slot s's edge (zero-started, like the sums of
// three or more).
Eigen::Vector3d EdgeNormal(const MeshDistanceField::Impl& m, int s) {
  const int partner = m.edge_partner[s];
  if (partner <= -2) return m.many_normals.col(-2 - partner);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  sum += FaceNormal(*m.mesh, s / 3);
  if (partner >= 0) sum += FaceNormal(*m.mesh, partner / 3);
  return sum;
}

}  // namespace

MeshDistanceField::MeshDistanceField(const TriangleMesh& mesh)
    : MeshDistanceField(std::make_shared<const TriangleMesh>(mesh)) {}

MeshDistanceField::MeshDistanceField(std::shared_ptr<const TriangleMesh> shared_mesh)
    : MeshDistanceField(std::move(shared_mesh), nullptr) {}

MeshDistanceField::MeshDistanceField(std::shared_ptr<const TriangleMesh> shared_mesh,
                                     internal::MeshIndex* index) {
  if (shared_mesh == nullptr) throw std::invalid_argument("MeshDistanceField: no mesh");
  const TriangleMesh& mesh = *shared_mesh;
  ValidateMesh(mesh, "MeshDistanceField");
  auto impl = std::make_shared<Impl>();
  impl->mesh = std::move(shared_mesh);
  const int nt = mesh.num_triangles(), nv = mesh.num_vertices();
  impl->vertex_normal = Eigen::Matrix3Xd::Zero(3, nv);
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector3d p[3] = {mesh.vertices.col(mesh.triangles(0, t)),
                                  mesh.vertices.col(mesh.triangles(1, t)),
                                  mesh.vertices.col(mesh.triangles(2, t))};
    const Eigen::Vector3d n = FaceNormal(mesh, t);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      impl->vertex_normal.col(mesh.triangles(k, t)) += angle * n;
    }
  }
  {
    internal::EdgeGroups local;
    if (index == nullptr) local = internal::GroupEdges(mesh);
    const internal::EdgeGroups& edges = index != nullptr ? index->edges : local;
    impl->edge_partner.assign(3 * static_cast<size_t>(nt), -1);
    std::vector<Eigen::Vector3d> many;
    for (int g = 0; g < edges.num_groups(); ++g) {
      const int b = edges.group_begin[g], e = edges.group_begin[g + 1];
      if (e - b == 2) {
        impl->edge_partner[edges.slots[b]] = edges.slots[b + 1];
        impl->edge_partner[edges.slots[b + 1]] = edges.slots[b];
      } else if (e - b > 2) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (int i = b; i < e; ++i) sum += FaceNormal(mesh, edges.slots[i] / 3);
        for (int i = b; i < e; ++i)
          impl->edge_partner[edges.slots[i]] = -2 - static_cast<int>(many.size());
        many.push_back(sum);
      }
    }
    impl->many_normals.resize(3, static_cast<Eigen::Index>(many.size()));
    for (size_t i = 0; i < many.size(); ++i) impl->many_normals.col(i) = many[i];
  }
  {
    // The vertex tree first, while little else is held: its inputs are freed before the larger
    // triangle tree's are allocated (a lower peak on large scans).
    std::vector<char> used(nv, 0);
    for (int t = 0; t < nt; ++t) {
      for (int k = 0; k < 3; ++k) used[mesh.triangles(k, t)] = 1;
    }
    std::vector<int> used_vertices;
    internal::BoxVector points;
    used_vertices.reserve(nv);
    points.reserve(nv);
    for (int v = 0; v < nv; ++v) {
      if (!used[v]) continue;
      used_vertices.push_back(v);
      points.emplace_back(mesh.vertices.col(v), mesh.vertices.col(v));
    }
    impl->vertex_tree = internal::AabbTree(points);
    impl->tree_vertex.resize(used_vertices.size());
    for (size_t i = 0; i < used_vertices.size(); ++i) {
      impl->tree_vertex[i] = used_vertices[impl->vertex_tree.order()[i]];
    }
  }
  impl->nearest = index != nullptr
                      ? internal::NearestTriangleTree(mesh, std::move(index->triangle_tree))
                      : internal::NearestTriangleTree(mesh);
  impl_ = std::move(impl);
}

double MeshDistanceField::UnsignedDistance(const Eigen::Vector3d& p, double upper_bound) const {
  const internal::NearestTriangle best = impl_->nearest.Find(p, upper_bound * upper_bound);
  return best.slot < 0 ? upper_bound : std::sqrt(best.d2);
}

namespace {

// The signed distance of p from a surface point found by a search (sign: the pseudo-normal of the
// feature the point lies on).
SignedDistanceResult FromNearest(const MeshDistanceField::Impl& m, const Eigen::Vector3d& p,
                                 const internal::NearestTriangle& best) {
  SignedDistanceResult r;
  const int t = m.nearest.tree().order()[best.slot];
  r.triangle = t;
  r.closest_point = best.point;
  Eigen::Vector3d pseudo;
  using F = internal::TriangleFeature;
  const TriangleMesh& mesh = *m.mesh;
  switch (best.feature) {
    case F::kFace:
      pseudo = FaceNormal(mesh, t);
      break;
    case F::kEdge01:
      pseudo = EdgeNormal(m, 3 * t + 0);
      break;
    case F::kEdge12:
      pseudo = EdgeNormal(m, 3 * t + 1);
      break;
    case F::kEdge20:
      pseudo = EdgeNormal(m, 3 * t + 2);
      break;
    case F::kVertex0:
      pseudo = m.vertex_normal.col(mesh.triangles(0, t));
      break;
    case F::kVertex1:
      pseudo = m.vertex_normal.col(mesh.triangles(1, t));
      break;
    default:
      pseudo = m.vertex_normal.col(mesh.triangles(2, t));
      break;
  }
  const Eigen::Vector3d diff = p - best.point;
  const double dist = std::sqrt(best.d2);
  const double side = diff.dot(pseudo);
  const double sign = side < 0 ? -1.0 : 1.0;
  r.distance = sign * dist;
  if (dist > 1e-14) {
    r.gradient = sign * diff / dist;
  } else {
    const double len = pseudo.norm();
    r.gradient = len > 0 ? Eigen::Vector3d(pseudo / len) : FaceNormal(mesh, t);
  }
  return r;
}

}  // namespace

SignedDistanceResult MeshDistanceField::SignedDistance(const Eigen::Vector3d& p) const {
  return FromNearest(*impl_, p, impl_->nearest.Find(p, std::numeric_limits<double>::infinity()));
}

bool MeshDistanceField::SignedDistanceWithin(const Eigen::Vector3d& p, double bound,
                                             SignedDistanceResult* out) const {
  // The traversal visits the boxes nearer than the bound in the same order as the unbounded one,
  // so it ends on the same nearest point.
  const internal::NearestTriangle best = impl_->nearest.Find(p, bound * bound);
  if (best.slot < 0) return false;
  *out = FromNearest(*impl_, p, best);
  return true;
}

SignedDistanceResult MeshDistanceField::SignedDistance(const Eigen::Vector3d& p, double exact_below,
                                                       double relative_tolerance,
                                                       bool* exact) const {
  const double band2 = exact_below > 0 ? exact_below * exact_below : 0.0;
  const internal::NearestTriangle best =
      impl_->nearest.FindWithin(p, band2, 1.0 + std::max(0.0, relative_tolerance));
  // Nearer than the band: the true nearest point is nearer still, so the search found it.
  *exact = best.d2 < band2 || relative_tolerance <= 0;
  return FromNearest(*impl_, p, best);
}

namespace {

// The faces of a polytope that bound it in the 14 directions of a 14-DOP (the axes and the cube
// diagonals of its frame): the face whose outward normal is nearest each direction. Enough faces
// to cut most boxes outside the polytope, far fewer than a hull has.
constexpr int kCutFaces = 14;
std::array<int, kCutFaces> CutFaces(const Eigen::Matrix4Xd& planes_S) {
  static constexpr double kDirections[kCutFaces][3] = {
      {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0}, {0, 0, 1},   {0, 0, -1},  {1, 1, 1},
      {1, 1, -1}, {1, -1, 1}, {1, -1, -1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}};
  std::array<int, kCutFaces> faces{};
  for (int k = 0; k < kCutFaces; ++k) {
    const Eigen::Vector3d dir(kDirections[k][0], kDirections[k][1], kDirections[k][2]);
    double best = -std::numeric_limits<double>::infinity();
    for (int f = 0; f < planes_S.cols(); ++f) {
      const double c = planes_S.col(f).head<3>().dot(dir);
      if (c > best) best = c, faces[k] = f;
    }
  }
  return faces;
}

// Upper bound on the depth, min_f -(n_f . p_S + d_f), of any point of `box` (frame O): per plane,
// the box's deepest point behind it, computed from the box centre and half extents (with a margin
// of 1e-9 of the terms, far above their round-off, so that the bound is never below a computed
// depth), minimised over face *hint (the face that cut the last box or vertex: neighbouring boxes
// are mostly cut by the same one) and the cut faces. The minimum over some faces bounds the depth
// from above as the minimum over all does, so the search stays exact; a box that only other faces
// cut is descended into instead of pruned. Stops at the first face that leaves the bound at or
// below `floor`, and makes it the hint.
double DepthBound(const Eigen::AlignedBox3d& box, const Eigen::Matrix4Xd& planes_S,
                  const Eigen::Isometry3d& X_SO, double floor,
                  const std::array<int, kCutFaces>& cut, int* hint) {
  const Eigen::Vector3d c_S = X_SO * box.center();
  const Eigen::Vector3d h = 0.5 * box.sizes();
  const Eigen::Matrix3d& R = X_SO.linear();
  auto plane_bound = [&](int f) {
    const Eigen::Vector3d n = planes_S.col(f).head<3>();
    const double centre = n.dot(c_S) + planes_S(3, f);
    const double spread = std::abs(n.dot(R.col(0))) * h.x() + std::abs(n.dot(R.col(1))) * h.y() +
                          std::abs(n.dot(R.col(2))) * h.z();
    const double margin = 1e-9 * (std::abs(centre) + std::abs(planes_S(3, f)) + spread) + 1e-15;
    return spread - centre + margin;
  };
  double bound = plane_bound(*hint);
  for (int k = 0; k < kCutFaces && bound > floor; ++k) {
    bound = std::min(bound, plane_bound(cut[k]));
    if (bound <= floor) *hint = cut[k];
  }
  return bound;
}

}  // namespace

MeshDistanceField::VertexPenetration MeshDistanceField::DeepestVertexInside(
    const Eigen::Matrix4Xd& planes_S, const Eigen::Isometry3d& X_SO,
    const Eigen::AlignedBox3d& bounds_O, double min_depth) const {
  VertexPenetration best;
  best.depth = std::max(min_depth, 0.0);
  const Impl& m = *impl_;
  if (m.vertex_tree.empty() || planes_S.cols() == 0) return VertexPenetration{};
  const auto& nodes = m.vertex_tree.nodes();
  // Branch and bound: a subtree is skipped when its box misses bounds_O or when no point of its
  // box can be deeper than the best so far (DepthBound), so the cost grows with the tree depth
  // and the vertices near the deepest, not with the vertices in bounds_O. The answer is the one
  // of visiting every leaf that meets bounds_O, right subtree first, keeping the first strictly
  // deepest vertex: ties are broken by that order (larger leaf begin first, then leaf order).
  int best_leaf_begin = -1, best_entry = -1;
  int hint = 0;  // the face that cut the last box or vertex (see DepthBound)
  const std::array<int, kCutFaces> cut = CutFaces(planes_S);
  struct Entry {
    int node;
    double bound;
  };
  std::array<Entry, 2 * internal::AabbTree::kMaxDepth + 2> stack;
  int top = 0;
  stack[top++] = {0, std::numeric_limits<double>::infinity()};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.bound < best.depth) continue;
    const internal::AabbTree::Node& node = nodes[e.node];
    if (!node.box.intersects(bounds_O)) continue;
    if (node.left >= 0) {
      const double bl = DepthBound(nodes[node.left].box, planes_S, X_SO, best.depth, cut, &hint);
      const double br = DepthBound(nodes[node.right].box, planes_S, X_SO, best.depth, cut, &hint);
      // The more promising child is visited first (pushed last).
      if (bl >= br) {
        if (br >= best.depth) stack[top++] = {node.right, br};
        if (bl >= best.depth) stack[top++] = {node.left, bl};
      } else {
        if (bl >= best.depth) stack[top++] = {node.left, bl};
        if (br >= best.depth) stack[top++] = {node.right, br};
      }
      continue;
    }
    for (int i = node.begin; i < node.end; ++i) {
      const int v = m.tree_vertex[i];
      const Eigen::Vector3d p_S = X_SO * m.mesh->vertices.col(v);
      // The hint face alone often shows the vertex is shallower than the best (depth <= behind).
      if (-(planes_S.col(hint).head<3>().dot(p_S) + planes_S(3, hint)) < best.depth) continue;
      // Depth = -(largest plane value); stop at the first face that leaves it shallower than the
      // best so far.
      int plane = -1;
      const double depth = -math::MaxPlaneValue(planes_S, p_S, -best.depth, &plane);
      if (depth < best.depth) hint = plane;
      const bool earlier = best_entry < 0 || node.begin > best_leaf_begin ||
                           (node.begin == best_leaf_begin && i < best_entry);
      if (depth > best.depth || (depth == best.depth && best_entry >= 0 && earlier)) {
        best = {depth, v, plane, m.mesh->vertices.col(v)};
        best_leaf_begin = node.begin;
        best_entry = i;
      }
    }
  }
  return best.vertex >= 0 ? best : VertexPenetration{};
}

void MeshDistanceField::VerticesNearPolytope(const Eigen::Matrix4Xd& planes_S,
                                             const Eigen::Isometry3d& X_SO,
                                             const Eigen::Vector3d& center_O, double radius,
                                             double below, std::vector<std::pair<double, int>>* out,
                                             int max_count) const {
  const Impl& m = *impl_;
  if (m.vertex_tree.empty() || !(radius >= 0)) return;
  const double r2 = radius * radius;
  // Boxes are pruned against r2 plus a relative margin far above the round-off of the two
  // squared distances, so every vertex that passes the exact test below is reached.
  const double prune2 = r2 * (1 + 1e-12) + 1e-300;
  // With max_count, the kept pairs sit at the end of *out in (value, vertex) order; once there
  // are max_count of them, `below` drops to just above the largest (equal values stay reachable:
  // duplicated vertices tie, and the vertex index decides).
  const size_t first = out->size();
  const size_t cap = max_count > 0 ? static_cast<size_t>(max_count) : 0;
  int hint = 0;
  const std::array<int, kCutFaces> cut = CutFaces(planes_S);
  const auto& nodes = m.vertex_tree.nodes();
  // Upper bound of the depth (minus the largest plane value) of a node's vertices; -infinity
  // when its box misses the ball. A box whose bound is at most -below holds no vertex with a
  // value below `below`.
  auto depth_bound = [&](int n) {
    const Eigen::AlignedBox3d& box = nodes[n].box;
    if (internal::SquaredDistanceToBox(box, center_O) > prune2) {
      return -std::numeric_limits<double>::infinity();
    }
    if (planes_S.cols() == 0) return std::numeric_limits<double>::infinity();
    return DepthBound(box, planes_S, X_SO, -below, cut, &hint);
  };
  struct Entry {
    int node;
    double depth;
  };
  std::array<Entry, internal::AabbTree::kMaxDepth + 2> stack;
  int top = 0;
  stack[top++] = {0, depth_bound(0)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (!(e.depth > -below)) continue;  // `below` may have dropped since it was pushed
    const internal::AabbTree::Node& node = nodes[e.node];
    if (node.left >= 0) {
      // The left child first, so that the output follows the tree; with max_count the deeper
      // child first (the right one on a tie), so that `below` drops sooner (the kept pairs do not
      // depend on the order).
      Entry first{node.left, depth_bound(node.left)}, second{node.right, depth_bound(node.right)};
      if (cap > 0 && second.depth >= first.depth) std::swap(first, second);
      if (second.depth > -below) stack[top++] = second;
      if (first.depth > -below) stack[top++] = first;  // popped next
      continue;
    }
    for (int i = node.begin; i < node.end; ++i) {
      const int v = m.tree_vertex[i];
      const Eigen::Vector3d p = m.mesh->vertices.col(v);
      if ((p - center_O).squaredNorm() > r2) continue;
      const double value = math::MaxPlaneValue(planes_S, X_SO * p);
      if (!(value < below)) continue;
      if (cap == 0) {
        out->emplace_back(value, v);
        continue;
      }
      const std::pair<double, int> entry(value, v);
      const auto at =
          std::upper_bound(out->begin() + static_cast<std::ptrdiff_t>(first), out->end(), entry);
      if (out->size() - first == cap) {
        if (at == out->end()) continue;
        out->pop_back();
      }
      out->insert(at, entry);
      if (out->size() - first == cap) {
        below = std::nextafter(out->back().first, std::numeric_limits<double>::infinity());
      }
    }
  }
}

}  // namespace trigrasp::meshes

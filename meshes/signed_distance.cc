#include "meshes/signed_distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "meshes/internal/geometry.h"

namespace trigrasp::meshes {

struct MeshDistanceField::Impl {
  TriangleMesh mesh;
  internal::AabbTree tree;
  Eigen::Matrix3Xd face_normal;    // 3 x T unit
  Eigen::Matrix3Xd edge_normal;    // 3 x 3T: edge k of t joins corners k, k+1 (unnormalised sum)
  Eigen::Matrix3Xd vertex_normal;  // 3 x V angle-weighted sum
  // Triangle vertices packed per triangle (cache-friendly): 9 doubles per triangle, tree order.
  std::vector<double> packed;
  // Vertices that triangles use, in their own tree (for DeepestVertexInside).
  internal::AabbTree vertex_tree;
  std::vector<int> tree_vertex;  // leaf entry -> mesh vertex index
};

MeshDistanceField::MeshDistanceField(const TriangleMesh& mesh) {
  ValidateMesh(mesh, "MeshDistanceField");
  auto impl = std::make_shared<Impl>();
  impl->mesh = mesh;
  const int nt = mesh.num_triangles(), nv = mesh.num_vertices();
  impl->face_normal.resize(3, nt);
  impl->vertex_normal = Eigen::Matrix3Xd::Zero(3, nv);
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector3d p[3] = {mesh.vertices.col(mesh.triangles(0, t)),
                                  mesh.vertices.col(mesh.triangles(1, t)),
                                  mesh.vertices.col(mesh.triangles(2, t))};
    Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double len = n.norm();
    n = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
    impl->face_normal.col(t) = n;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      impl->vertex_normal.col(mesh.triangles(k, t)) += angle * n;
    }
  }
  // Edge pseudo-normals: sum of the unit normals of every triangle using the edge.
  struct EdgeRef {
    std::int64_t key;
    int slot;  // 3 t + k
  };
  std::vector<EdgeRef> refs;
  refs.reserve(3 * nt);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t a = mesh.triangles(k, t), b = mesh.triangles((k + 1) % 3, t);
      refs.push_back({std::min(a, b) * nv + std::max(a, b), 3 * t + k});
    }
  }
  std::sort(refs.begin(), refs.end(),
            [](const EdgeRef& x, const EdgeRef& y) { return x.key < y.key; });
  impl->edge_normal.resize(3, 3 * nt);
  for (size_t i = 0; i < refs.size();) {
    size_t j = i;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    while (j < refs.size() && refs[j].key == refs[i].key)
      s += impl->face_normal.col(refs[j++].slot / 3);
    for (size_t q = i; q < j; ++q) impl->edge_normal.col(refs[q].slot) = s;
    i = j;
  }
  impl->tree = internal::AabbTree(internal::TriangleBoxes(mesh));
  std::vector<char> used(nv, 0);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) used[mesh.triangles(k, t)] = 1;
  }
  std::vector<int> used_vertices;
  std::vector<Eigen::AlignedBox3d> points;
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
  impl->packed.resize(9 * static_cast<size_t>(nt));
  const auto& order = impl->tree.order();
  for (int i = 0; i < nt; ++i) {
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        impl->packed[9 * i + 3 * k + c] = mesh.vertices(c, mesh.triangles(k, order[i]));
  }
  impl_ = std::move(impl);
}

namespace {

struct Nearest {
  double d2 = std::numeric_limits<double>::infinity();
  int slot = -1;  // position in tree order
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  internal::TriangleFeature feature = internal::TriangleFeature::kFace;
};

void FindNearest(const MeshDistanceField::Impl& m, const Eigen::Vector3d& p, Nearest* best) {
  const auto& nodes = m.tree.nodes();
  // Stack of (node, squared distance to its box): each box distance is computed once.
  struct Entry {
    int node;
    double d2;
  };
  Entry stack[2 * internal::AabbTree::kMaxDepth + 4];
  int top = 0;
  stack[top++] = {0, internal::SquaredDistanceToBox(nodes[0].box, p)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 >= best->d2) continue;
    const auto& node = nodes[e.node];
    if (node.left < 0) {
      for (int i = node.begin; i < node.end; ++i) {
        const double* q = &m.packed[9 * static_cast<size_t>(i)];
        internal::TriangleFeature f;
        const Eigen::Vector3d c = internal::ClosestPointOnTriangle(
            p, Eigen::Map<const Eigen::Vector3d>(q), Eigen::Map<const Eigen::Vector3d>(q + 3),
            Eigen::Map<const Eigen::Vector3d>(q + 6), &f);
        const double d2 = (c - p).squaredNorm();
        if (d2 < best->d2) {
          best->d2 = d2;
          best->slot = i;
          best->point = c;
          best->feature = f;
        }
      }
      continue;
    }
    // Visit the nearer child first (pushed last).
    const double dl = internal::SquaredDistanceToBox(nodes[node.left].box, p);
    const double dr = internal::SquaredDistanceToBox(nodes[node.right].box, p);
    if (dl < dr) {
      if (dr < best->d2) stack[top++] = {node.right, dr};
      stack[top++] = {node.left, dl};
    } else {
      if (dl < best->d2) stack[top++] = {node.left, dl};
      stack[top++] = {node.right, dr};
    }
  }
}

}  // namespace

double MeshDistanceField::UnsignedDistance(const Eigen::Vector3d& p, double upper_bound) const {
  Nearest best;
  best.d2 = upper_bound * upper_bound;
  FindNearest(*impl_, p, &best);
  return best.slot < 0 ? upper_bound : std::sqrt(best.d2);
}

SignedDistanceResult MeshDistanceField::SignedDistance(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  Nearest best;
  FindNearest(m, p, &best);
  SignedDistanceResult r;
  const int t = m.tree.order()[best.slot];
  r.triangle = t;
  r.closest_point = best.point;
  Eigen::Vector3d pseudo;
  using F = internal::TriangleFeature;
  switch (best.feature) {
    case F::kFace:
      pseudo = m.face_normal.col(t);
      break;
    case F::kEdge01:
      pseudo = m.edge_normal.col(3 * t + 0);
      break;
    case F::kEdge12:
      pseudo = m.edge_normal.col(3 * t + 1);
      break;
    case F::kEdge20:
      pseudo = m.edge_normal.col(3 * t + 2);
      break;
    case F::kVertex0:
      pseudo = m.vertex_normal.col(m.mesh.triangles(0, t));
      break;
    case F::kVertex1:
      pseudo = m.vertex_normal.col(m.mesh.triangles(1, t));
      break;
    default:
      pseudo = m.vertex_normal.col(m.mesh.triangles(2, t));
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
    r.gradient = len > 0 ? Eigen::Vector3d(pseudo / len) : Eigen::Vector3d(m.face_normal.col(t));
  }
  return r;
}

MeshDistanceField::VertexPenetration MeshDistanceField::DeepestVertexInside(
    const Eigen::Matrix4Xd& planes_S, const Eigen::Isometry3d& X_SO,
    const Eigen::AlignedBox3d& bounds_O, double min_depth) const {
  VertexPenetration best;
  best.depth = std::max(min_depth, 0.0);
  const Impl& m = *impl_;
  if (m.vertex_tree.empty() || planes_S.cols() == 0) return VertexPenetration{};
  const auto& nodes = m.vertex_tree.nodes();
  std::array<int, 2 * internal::AabbTree::kMaxDepth + 2> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const internal::AabbTree::Node& node = nodes[stack[--top]];
    if (!node.box.intersects(bounds_O)) continue;
    if (node.left >= 0) {
      stack[top++] = node.left;
      stack[top++] = node.right;
      continue;
    }
    for (int i = node.begin; i < node.end; ++i) {
      const int v = m.tree_vertex[i];
      const Eigen::Vector3d p_S = X_SO * m.mesh.vertices.col(v);
      // Depth = min over faces of the distance behind the face; stop at the first face that
      // leaves it no deeper than the best so far.
      double depth = std::numeric_limits<double>::infinity();
      int plane = -1;
      for (int f = 0; f < planes_S.cols() && depth > best.depth; ++f) {
        const double behind = -(planes_S.col(f).head<3>().dot(p_S) + planes_S(3, f));
        if (behind < depth) depth = behind, plane = f;
      }
      if (depth > best.depth) best = {depth, v, plane, m.mesh.vertices.col(v)};
    }
  }
  return best.vertex >= 0 ? best : VertexPenetration{};
}

}  // namespace trigrasp::meshes

#include "meshes/internal/nearest_triangle.h"

namespace trigrasp::meshes::internal {

NearestTriangleTree::NearestTriangleTree(const TriangleMesh& mesh, int threads)
    : tree_(TriangleBoxes(mesh), threads) {
  const int nt = mesh.num_triangles();
  packed_.resize(9 * static_cast<size_t>(nt));
  const auto& order = tree_.order();
  for (int i = 0; i < nt; ++i) {
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        packed_[9 * i + 3 * k + c] = mesh.vertices(c, mesh.triangles(k, order[i]));
  }
}

NearestTriangle NearestTriangleTree::Find(const Eigen::Vector3d& p, double max_d2) const {
  NearestTriangle best;
  best.d2 = max_d2;
  if (tree_.empty()) return best;
  const auto& nodes = tree_.nodes();
  // Stack of (node, squared distance to its box): each box distance is computed once.
  struct Entry {
    int node;
    double d2;
  };
  Entry stack[2 * AabbTree::kMaxDepth + 4];
  int top = 0;
  stack[top++] = {0, SquaredDistanceToBox(nodes[0].box, p)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 >= best.d2) continue;
    const auto& node = nodes[e.node];
    if (node.left < 0) {
      for (int i = node.begin; i < node.end; ++i) {
        const double* q = &packed_[9 * static_cast<size_t>(i)];
        TriangleFeature f;
        const Eigen::Vector3d c = ClosestPointOnTriangle(
            p, Eigen::Map<const Eigen::Vector3d>(q), Eigen::Map<const Eigen::Vector3d>(q + 3),
            Eigen::Map<const Eigen::Vector3d>(q + 6), &f);
        const double d2 = (c - p).squaredNorm();
        if (d2 < best.d2) {
          best.d2 = d2;
          best.slot = i;
          best.point = c;
          best.feature = f;
        }
      }
      continue;
    }
    // Visit the nearer child first (pushed last).
    const double dl = SquaredDistanceToBox(nodes[node.left].box, p);
    const double dr = SquaredDistanceToBox(nodes[node.right].box, p);
    if (dl < dr) {
      if (dr < best.d2) stack[top++] = {node.right, dr};
      stack[top++] = {node.left, dl};
    } else {
      if (dl < best.d2) stack[top++] = {node.left, dl};
      stack[top++] = {node.right, dr};
    }
  }
  return best;
}

}  // namespace trigrasp::meshes::internal

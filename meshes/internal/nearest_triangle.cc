#include "meshes/internal/nearest_triangle.h"

#include <limits>
#include <stdexcept>
#include <utility>

namespace trigrasp::meshes::internal {

NearestTriangleTree::NearestTriangleTree(const TriangleMesh& mesh, int threads)
    : NearestTriangleTree(mesh, AabbTree(TriangleBoxes(mesh), threads)) {}

NearestTriangleTree::NearestTriangleTree(const TriangleMesh& mesh, AabbTree tree)
    : tree_(std::move(tree)) {
  if (static_cast<int>(tree_.order().size()) != mesh.num_triangles()) {
    throw std::invalid_argument("NearestTriangleTree: the tree is not over this mesh's triangles");
  }
  const int nt = mesh.num_triangles();
  packed_.resize(9 * static_cast<size_t>(nt));
  const auto& order = tree_.order();
  for (int i = 0; i < nt; ++i) {
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        packed_[9 * i + 3 * k + c] = mesh.vertices(c, mesh.triangles(k, order[i]));
  }
}

namespace {

// Nearest-first traversal: skip(b, best_d2) says whether a box at squared distance b can be
// passed over given the best squared distance so far.
template <typename Skip>
NearestTriangle Search(const AabbTree& tree, const LargeVector<double>& packed,
                       const Eigen::Vector3d& p, double start_d2, const Skip& skip) {
  NearestTriangle best;
  best.d2 = start_d2;
  if (tree.empty()) return best;
  const auto& nodes = tree.nodes();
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
    if (skip(e.d2, best.d2)) continue;
    const auto& node = nodes[e.node];
    if (node.left < 0) {
      for (int i = node.begin; i < node.end; ++i) {
        const double* q = &packed[9 * static_cast<size_t>(i)];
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
      if (!skip(dr, best.d2)) stack[top++] = {node.right, dr};
      stack[top++] = {node.left, dl};
    } else {
      if (!skip(dl, best.d2)) stack[top++] = {node.left, dl};
      stack[top++] = {node.right, dr};
    }
  }
  return best;
}

}  // namespace

NearestTriangle NearestTriangleTree::Find(const Eigen::Vector3d& p, double max_d2) const {
  return Search(tree_, packed_, p, max_d2, [](double b, double best) { return b >= best; });
}

NearestTriangle NearestTriangleTree::FindWithin(const Eigen::Vector3d& p, double exact_below_d2,
                                                double factor) const {
  // Past the exact band a box is passed over when it cannot beat the best by the factor.
  const double f2 = factor * factor;
  return Search(
      tree_, packed_, p, std::numeric_limits<double>::infinity(),
      [&](double b, double best) { return b >= best || (b >= exact_below_d2 && b * f2 >= best); });
}

}  // namespace trigrasp::meshes::internal

#pragma once
// Nearest triangle of a mesh to a point: an AABB tree with the triangles packed in tree order.

#include <Eigen/Core>
#include <vector>

#include "meshes/internal/geometry.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes::internal {

/// Result of NearestTriangleTree::Find.
struct NearestTriangle {
  double d2 = 0;  ///< squared distance to the closest point.
  int slot = -1;  ///< position in tree order (tree().order()[slot] is the triangle), -1: none.
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< closest point.
  TriangleFeature feature = TriangleFeature::kFace;
};

/// Exact closest point on a triangle mesh by nearest-first traversal of an AABB tree (median
/// split, see AabbTree). Immutable, allocation-free queries.
class NearestTriangleTree {
 public:
  NearestTriangleTree() = default;
  /// The tree over the mesh's triangles; `threads` builds subtrees in parallel (same tree).
  explicit NearestTriangleTree(const TriangleMesh& mesh, int threads = 1);
  /// Over `tree`, which must be AabbTree(TriangleBoxes(mesh)) (e.g. the analysis' tree).
  NearestTriangleTree(const TriangleMesh& mesh, AabbTree tree);

  /// The closest point of the mesh to p if it is closer than sqrt(max_d2) (else slot = -1 and
  /// d2 = max_d2).
  NearestTriangle Find(const Eigen::Vector3d& p, double max_d2) const;

  /// A point of the mesh whose distance d~ is exact when the mesh comes nearer p than
  /// sqrt(exact_below_d2), and otherwise within a factor `factor` (>= 1) of the exact d (d <= d~ <=
  /// factor d). Exact near the surface; far queries prune every subtree that cannot beat the best
  /// by that factor, so their cost does not grow with the mesh resolution as an exact far query's
  /// does (the exact one visits every patch whose box lies within d of p). Never slot -1 on a
  /// non-empty tree.
  NearestTriangle FindWithin(const Eigen::Vector3d& p, double exact_below_d2, double factor) const;

  /// The tree (order() maps tree slots to triangles).
  const AabbTree& tree() const { return tree_; }

 private:
  AabbTree tree_;
  // Triangle vertices packed per triangle (cache-friendly): 9 doubles per triangle, tree order.
  LargeVector<double> packed_;
};

}  // namespace trigrasp::meshes::internal

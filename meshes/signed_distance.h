#pragma once
// Point-to-mesh signed distance with an own AABB tree (FCL 0.7's is broken for meshes).

#include <Eigen/Core>
#include <limits>
#include <memory>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {

/// Signed distance of a query point to a surface, in the object frame O.
struct SignedDistanceResult {
  double distance = 0;  ///< < 0 inside, > 0 outside (metres).
  /// d(distance)/d(p): unit vector (p - closest) / distance, or the surface normal on the surface.
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Vector3d closest_point = Eigen::Vector3d::Zero();  ///< nearest surface point.
  int triangle = -1;  ///< triangle of closest_point; -1 for an analytic primitive.
};

/// @brief Exact closest point on a triangle mesh (AABB tree, nearest-first traversal) with the
/// sign from angle-weighted pseudo-normals (Baerentzen & Aanaes 2005) of the closest feature
/// (face, edge or vertex, by vertex index).
///
/// The sign is exact for closed, consistently oriented, non-self-intersecting meshes; for open
/// meshes it is the side of the nearest surface. Immutable, thread-safe, allocation-free queries;
/// typically O(log T).
class MeshDistanceField {
 public:
  /// @throws std::invalid_argument if the mesh is invalid (see ValidateMesh).
  explicit MeshDistanceField(const TriangleMesh& mesh);

  /// Signed distance, gradient and closest point of p_OQ.
  SignedDistanceResult SignedDistance(const Eigen::Vector3d& p_OQ) const;

  /// Unsigned distance only, pruned by `upper_bound` (returns upper_bound if nothing is closer).
  double UnsignedDistance(const Eigen::Vector3d& p_OQ,
                          double upper_bound = std::numeric_limits<double>::infinity()) const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace trigrasp::meshes

#pragma once
// Hand-link-vs-object collision and distance queries (FCL 0.7 behind a pimpl; FCL types hidden).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "meshes/object_model.h"

namespace trigrasp::meshes {

/// @brief A convex polytope (e.g. a hand link's collision hull) in its own frame S: the convex
/// hull (Qhull) of the given points. Immutable, cheap to copy.
class ConvexShape {
 public:
  /// @brief Convex hull of `points_S` (3 x N, N >= 4, not coplanar).
  /// @throws std::invalid_argument if there are too few points, non-finite ones, or no volume.
  static ConvexShape FromPoints(const Eigen::Matrix3Xd& points_S);
  /// Hull vertices (3 x V) in frame S.
  const Eigen::Matrix3Xd& vertices() const;
  /// Hull as a closed triangle mesh in frame S (outward normals).
  const TriangleMesh& mesh() const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
  friend class ObjectCollisionModel;
};

/// Options of ObjectCollisionModel::Distance (FCL's DistanceRequest).
struct DistanceRequest {
  /// When the shapes overlap, estimate the penetration depth from the object's signed distance
  /// at the hull vertices of the shape (FCL 0.7's mesh penetration is unreliable).
  bool enable_penetration = true;
};

/// Distance between a shape A (at a pose) and the object B, in the object frame O.
struct DistanceResult {
  /// > 0: separation (exact, FCL GJK on the OBBRSS tree). <= 0: in contact / overlapping; with
  /// enable_penetration, minus the deepest shape-hull vertex inside the object (0 when the
  /// overlap contains no hull vertex of A, e.g. an object edge poking into a face of A).
  double distance = 0;
  bool collision = false;                          ///< the shapes overlap (FCL collide).
  Eigen::Vector3d p_OA = Eigen::Vector3d::Zero();  ///< witness point on A.
  Eigen::Vector3d p_OB = Eigen::Vector3d::Zero();  ///< witness point on B.
};

/// @brief FCL collision model of an object: fcl::BVHModel<OBBRSS> of its mesh (box, sphere and
/// cylinder primitives use FCL's analytic shapes). Immutable; queries are const and may run in
/// parallel (FCL allocates internally per query).
class ObjectCollisionModel {
 public:
  explicit ObjectCollisionModel(const ObjectModel& object);

  /// Does shape A at pose X_OA overlap the object (see DistanceResult::collision)?
  bool Collide(const ConvexShape& shape, const Eigen::Isometry3d& X_OA) const;

  /// Distance and witness points between shape A at X_OA and the object.
  DistanceResult Distance(const ConvexShape& shape, const Eigen::Isometry3d& X_OA,
                          const DistanceRequest& request = {}) const;

  const ObjectModel& object() const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace trigrasp::meshes

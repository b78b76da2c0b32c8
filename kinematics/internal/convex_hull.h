#pragma once
// Private: convex hull of a link's collision points (Qhull) and its distance-query samples.

#include <Eigen/Core>
#include <string>

#include "kinematics/hand_model.h"

namespace trigrasp::kinematics::internal {

/// Largest link accepted: half the diagonal of the collision points' bounding box [m]. A hand
/// link beyond it is a unit mistake (a URDF in millimetres read as metres).
inline constexpr double kMaxLinkRadius = 2.0;

/// Most surface sample candidates (edge points + triangle grid points) per hull. When `spacing`
/// would give more, it is enlarged until the count fits, so a huge link loads in bounded time and
/// memory. The bundled Barrett hulls need at most 12,792 (bh280 palm) and are unaffected.
inline constexpr double kMaxSampleCandidates = 50000;

/// Convex hull of `points` (3 x N, link frame) with outward triangles and facet planes, sample
/// points (hull vertices plus a barycentric grid on each triangle with edge spacing <=
/// `spacing`, enlarged when needed to stay within kMaxSampleCandidates), and the bounding sphere
/// (centre of the vertex bounding box).
/// @throws std::invalid_argument starting with `what` when a point is not finite, the points
/// span more than 2 * kMaxLinkRadius, or Qhull fails (e.g. flat input).
LinkHull BuildHull(const Eigen::Matrix3Xd& points, double spacing, const std::string& what);

}  // namespace trigrasp::kinematics::internal

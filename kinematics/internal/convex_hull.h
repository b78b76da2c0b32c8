#pragma once
// Private: convex hull of a link's collision points (Qhull) and its distance-query samples.

#include <Eigen/Core>
#include <string>

#include "kinematics/hand_model.h"

namespace trigrasp::kinematics::internal {

/// Convex hull of `points` (3 x N, link frame) with outward triangles and facet planes, sample
/// points (hull vertices plus a barycentric grid on each triangle with edge spacing <=
/// `spacing`), and the bounding sphere (centre of the vertex bounding box).
/// @throws std::invalid_argument starting with `what` when Qhull fails (e.g. flat input).
LinkHull BuildHull(const Eigen::Matrix3Xd& points, double spacing, const std::string& what);

}  // namespace trigrasp::kinematics::internal

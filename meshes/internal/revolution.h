#pragma once
// Closed meshes of surfaces of revolution about the z axis.

#include <Eigen/Core>
#include <vector>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes::internal {

/// Profile (r, z) from the bottom pole to the top pole: the first and last points must have
/// r = 0 (poles); interior points r > 0. Each interior point becomes a ring of `segments`
/// vertices. The result is closed, outward-oriented, with no duplicated vertices.
TriangleMesh RevolveProfile(const std::vector<Eigen::Vector2d>& profile, int segments);

}  // namespace trigrasp::meshes::internal

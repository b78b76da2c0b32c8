#pragma once
// Convex hull of a 3-D point set (Qhull, reentrant C++ interface; Qhull types stay private).

#include <Eigen/Core>
#include <string>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {

/// A convex hull as a closed triangle mesh and the plane of each of its triangles.
struct ConvexHull {
  /// Hull vertices (the input points Qhull keeps, in the order the facets first use them) and
  /// triangles, counter-clockwise seen from outside.
  TriangleMesh mesh;
  /// One column [n; d] per triangle: Qhull's unit outward facet normal n and offset d, so that
  /// n . p + d = 0 on the facet and < 0 inside.
  Eigen::Matrix4Xd planes;
};

/// @brief Convex hull of `points` (3 x N) with Qhull's triangulated facets (option Qt).
/// Deterministic: the same points in the same order give the same hull.
/// @throws std::invalid_argument starting with `what` for fewer than 4 points, or when Qhull
///   fails (flat or otherwise degenerate points; the message carries Qhull's first line).
ConvexHull ComputeConvexHull(const Eigen::Matrix3Xd& points, const std::string& what);

}  // namespace trigrasp::meshes

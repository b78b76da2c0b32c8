#pragma once
// Full-resolution scan scaling (scaling_benchmark --scans): loading, analysis, fitting and
// whole-process `trigrasp info` / `trigrasp plan` on closed ellipsoids of 16 k to 2.6 M triangles
// and on the bundled YCB scans, written as Markdown.

#include <Eigen/Core>

#include "meshes/triangle_mesh.h"

namespace trigrasp::benchmarks {

/// @brief Closed, consistently outward geodesic ellipsoid: every face of an icosahedron split
/// into frequency^2 triangles, the vertices projected onto the unit sphere and scaled by
/// `semi_axes` (x, y, z). 20 f^2 triangles and 10 f^2 + 2 vertices, each position once.
meshes::TriangleMesh GeodesicEllipsoid(int frequency, const Eigen::Vector3d& semi_axes);

/// Entry point of `scaling_benchmark --scans [options]` (argv[0] is "--scans"); see --help.
int RunScanScaling(int argc, char** argv);

}  // namespace trigrasp::benchmarks

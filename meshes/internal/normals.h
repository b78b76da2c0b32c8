#pragma once
// Face normals and crease-aware, area-weighted corner normals of a triangle mesh.

#include <Eigen/Core>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes::internal {

/// Writes the unit face normal of triangle t (zero for a zero-area triangle) to
/// face + t * stride, and the unit normal of its corner k to corner + t * stride + 3 k: the
/// normalised sum of the area-weighted normals (cross products) of the triangles sharing that
/// vertex index whose unit normals are within `crease_angle` of t's (the face normal when the
/// sum vanishes). `stride` is in doubles (e.g. a record of 12 doubles holding both).
void ComputeMeshNormals(const TriangleMesh& mesh, double crease_angle, double* face, double* corner,
                        int stride);

}  // namespace trigrasp::meshes::internal

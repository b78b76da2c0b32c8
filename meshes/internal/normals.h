#pragma once
// Face normals and crease-aware, area-weighted corner normals of a triangle mesh.

#include <Eigen/Core>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes::internal {

struct MeshNormals {
  Eigen::Matrix3Xd face;    ///< 3 x T unit face normals (zero for zero-area triangles).
  Eigen::Matrix3Xd corner;  ///< 3 x 3T unit corner normals, column 3 t + k for corner k of t.
};

/// Corner k of triangle t gets the normalised sum of the area-weighted normals (cross products)
/// of the triangles sharing that vertex index whose unit normals are within `crease_angle` of t's.
MeshNormals ComputeMeshNormals(const TriangleMesh& mesh, double crease_angle);

/// (1-u-v) n0 + u n1 + v n2 of triangle t's corner normals, normalised.
inline Eigen::Vector3d InterpolateCornerNormals(const MeshNormals& n, int t,
                                                const Eigen::Vector2d& bc) {
  Eigen::Vector3d s = (1 - bc.x() - bc.y()) * n.corner.col(3 * t) +
                      bc.x() * n.corner.col(3 * t + 1) + bc.y() * n.corner.col(3 * t + 2);
  const double len = s.norm();
  return len > 0 ? Eigen::Vector3d(s / len) : Eigen::Vector3d(n.face.col(t));
}

}  // namespace trigrasp::meshes::internal

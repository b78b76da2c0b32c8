#pragma once
// Private: reading link mesh vertices (binary STL directly, everything else through assimp).

#include <Eigen/Core>
#include <string>

namespace trigrasp::kinematics::internal {

/// Every vertex of a mesh file (3 x V, file units). Binary STL (recognised by its size,
/// 84 + 50 n bytes, whatever its header says) is read directly; other formats through assimp.
/// @throws std::invalid_argument naming the file when it cannot be read or has no vertex.
Eigen::Matrix3Xd LoadMeshVertices(const std::string& path);

}  // namespace trigrasp::kinematics::internal

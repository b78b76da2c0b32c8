#include "kinematics/internal/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

namespace trigrasp::kinematics::internal {

Eigen::Matrix3Xd LoadMeshVertices(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open mesh file");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ull * n && n > 0) {
      Eigen::Matrix3Xd v(3, 3 * n);
      for (std::uint32_t t = 0; t < n; ++t) {
        const char* rec = bytes.data() + 84 + 50ull * t + 12;  // skip the facet normal
        for (int k = 0; k < 3; ++k) {
          float xyz[3];
          std::memcpy(xyz, rec + 12 * k, 12);
          v.col(3 * t + k) = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
        }
      }
      if (!v.allFinite()) throw std::invalid_argument(path + ": non-finite vertex");
      return v;
    }
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (!scene || !scene->mRootNode) {
    throw std::invalid_argument(path + ": cannot read mesh (" + importer.GetErrorString() + ")");
  }
  // Node transforms are applied (COLLADA files may place meshes under transformed nodes).
  std::vector<Eigen::Vector3d> pts;
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack = {{scene->mRootNode, aiMatrix4x4()}};
  while (!stack.empty()) {
    auto [node, parent] = stack.back();
    stack.pop_back();
    const aiMatrix4x4 M = parent * node->mTransformation;
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
      for (unsigned k = 0; k < mesh->mNumVertices; ++k) {
        const aiVector3D p = M * mesh->mVertices[k];
        pts.emplace_back(p.x, p.y, p.z);
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) stack.push_back({node->mChildren[c], M});
  }
  if (pts.empty()) throw std::invalid_argument(path + ": mesh has no vertex");
  Eigen::Matrix3Xd v(3, pts.size());
  for (size_t i = 0; i < pts.size(); ++i) v.col(i) = pts[i];
  if (!v.allFinite()) throw std::invalid_argument(path + ": non-finite vertex");
  return v;
}

}  // namespace trigrasp::kinematics::internal

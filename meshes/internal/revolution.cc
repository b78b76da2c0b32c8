#include "meshes/internal/revolution.h"

#include <cmath>
#include <stdexcept>

namespace trigrasp::meshes::internal {

TriangleMesh RevolveProfile(const std::vector<Eigen::Vector2d>& profile, int segments) {
  const int m = static_cast<int>(profile.size());
  if (m < 3 || profile.front().x() != 0 || profile.back().x() != 0 || segments < 3) {
    throw std::invalid_argument("RevolveProfile: profile needs poles at both ends");
  }
  const int rings = m - 2;
  TriangleMesh mesh;
  mesh.vertices.resize(3, 2 + rings * segments);
  mesh.vertices.col(0) = Eigen::Vector3d(0, 0, profile.front().y());
  for (int i = 0; i < rings; ++i) {
    const double r = profile[i + 1].x(), z = profile[i + 1].y();
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * M_PI * j / segments;
      mesh.vertices.col(1 + i * segments + j) =
          Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z);
    }
  }
  const int top = 1 + rings * segments;
  mesh.vertices.col(top) = Eigen::Vector3d(0, 0, profile.back().y());
  auto ring = [&](int i, int j) { return 1 + i * segments + (j % segments); };
  std::vector<Eigen::Vector3i> tris;
  for (int j = 0; j < segments; ++j) tris.emplace_back(0, ring(0, j + 1), ring(0, j));
  for (int i = 0; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const int a = ring(i, j), b = ring(i, j + 1), c = ring(i + 1, j + 1), d = ring(i + 1, j);
      tris.emplace_back(a, b, c);
      tris.emplace_back(a, c, d);
    }
  }
  for (int j = 0; j < segments; ++j)
    tris.emplace_back(top, ring(rings - 1, j), ring(rings - 1, j + 1));
  mesh.triangles.resize(3, static_cast<int>(tris.size()));
  for (size_t t = 0; t < tris.size(); ++t) mesh.triangles.col(t) = tris[t];
  return mesh;
}

}  // namespace trigrasp::meshes::internal

#include "meshes/internal/normals.h"

#include <cmath>
#include <vector>

namespace trigrasp::meshes::internal {

void ComputeMeshNormals(const TriangleMesh& mesh, double crease_angle, double* face, double* corner,
                        int stride) {
  const int nt = mesh.num_triangles(), nv = mesh.num_vertices();
  Eigen::Matrix3Xd weighted(3, nt);
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(0, t));
    const Eigen::Vector3d b = mesh.vertices.col(mesh.triangles(1, t));
    const Eigen::Vector3d c = mesh.vertices.col(mesh.triangles(2, t));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    weighted.col(t) = n;  // |n| = 2 area: area weighting
    const double len = n.norm();
    Eigen::Map<Eigen::Vector3d>(face + static_cast<size_t>(t) * stride) =
        len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
  }
  auto unit = [&](int t) {
    return Eigen::Map<const Eigen::Vector3d>(face + static_cast<size_t>(t) * stride);
  };
  // Vertex -> incident triangles (CSR).
  std::vector<int> start(nv + 1, 0);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) ++start[mesh.triangles(k, t) + 1];
  for (int i = 0; i < nv; ++i) start[i + 1] += start[i];
  std::vector<int> fill(start.begin(), start.end() - 1), incident(start[nv]);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) incident[fill[mesh.triangles(k, t)]++] = t;
  const double cos_crease = std::cos(crease_angle);
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector3d nf = unit(t);
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles(k, t);
      Eigen::Vector3d s = Eigen::Vector3d::Zero();
      for (int i = start[v]; i < start[v + 1]; ++i) {
        const int o = incident[i];
        if (unit(o).dot(nf) >= cos_crease) s += weighted.col(o);
      }
      const double len = s.norm();
      Eigen::Map<Eigen::Vector3d>(corner + static_cast<size_t>(t) * stride + 3 * k) =
          len > 0 ? Eigen::Vector3d(s / len) : nf;
    }
  }
}

}  // namespace trigrasp::meshes::internal

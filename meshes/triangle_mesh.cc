#include "meshes/triangle_mesh.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace trigrasp::meshes {

void ValidateMesh(const TriangleMesh& mesh, const std::string& what) {
  if (mesh.num_triangles() == 0) throw std::invalid_argument(what + ": mesh has no triangles");
  if (!mesh.vertices.allFinite()) {
    throw std::invalid_argument(what + ": mesh has NaN or infinite vertex coordinates");
  }
  if (mesh.triangles.minCoeff() < 0 || mesh.triangles.maxCoeff() >= mesh.num_vertices()) {
    throw std::invalid_argument(what + ": triangle index out of range");
  }
}

int DropDegenerateTriangles(TriangleMesh* mesh) {
  int kept = 0;
  const int n = mesh->num_triangles();
  for (int t = 0; t < n; ++t) {
    const Eigen::Vector3i tri = mesh->triangles.col(t);
    bool degenerate = tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0];
    if (!degenerate) {
      const Eigen::Vector3d a = mesh->vertices.col(tri[0]), b = mesh->vertices.col(tri[1]),
                            c = mesh->vertices.col(tri[2]);
      const double longest =
          std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
      degenerate = !((b - a).cross(c - a).norm() > 1e-12 * longest);
    }
    if (!degenerate) mesh->triangles.col(kept++) = tri;
  }
  mesh->triangles.conservativeResize(3, kept);
  return n - kept;
}

Eigen::AlignedBox3d MeshBounds(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (int i = 0; i < mesh.num_vertices(); ++i) box.extend(mesh.vertices.col(i));
  return box;
}

void AppendMesh(const TriangleMesh& b, TriangleMesh* a) {
  const int nv = a->num_vertices(), nt = a->num_triangles();
  a->vertices.conservativeResize(3, nv + b.num_vertices());
  a->vertices.rightCols(b.num_vertices()) = b.vertices;
  a->triangles.conservativeResize(3, nt + b.num_triangles());
  a->triangles.rightCols(b.num_triangles()) = b.triangles.array() + nv;
}

TriangleMesh TransformMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X_AB) {
  TriangleMesh out = mesh;
  out.vertices = (X_AB.linear() * mesh.vertices).colwise() + X_AB.translation();
  return out;
}

MeshMassProperties ComputeMassProperties(const TriangleMesh& mesh, bool solid) {
  MeshMassProperties mp;
  // Integrals of 1, x, y, z, x^2, y^2, z^2, xy, yz, zx over the solid (Eberly, "Polyhedral
  // Mass Properties", via the divergence theorem) — relative to a reference point near the mesh
  // to limit round-off.
  const Eigen::Vector3d ref =
      mesh.num_vertices() > 0 ? Eigen::Vector3d(mesh.vertices.col(0)) : Eigen::Vector3d::Zero();
  double intg[10] = {0};
  Eigen::Vector3d area_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d area_second = Eigen::Matrix3d::Zero();
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3d p0 = mesh.vertices.col(mesh.triangles(0, t)) - ref;
    const Eigen::Vector3d p1 = mesh.vertices.col(mesh.triangles(1, t)) - ref;
    const Eigen::Vector3d p2 = mesh.vertices.col(mesh.triangles(2, t)) - ref;
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    const double area = 0.5 * n.norm();
    mp.area += area;
    area_moment += area * (p0 + p1 + p2) / 3.0;
    // Exact surface second moment of a triangle: A/12 (sum p_i p_i^T + (sum p_i)(sum p_i)^T).
    const Eigen::Vector3d s = p0 + p1 + p2;
    area_second +=
        area / 12.0 *
        (p0 * p0.transpose() + p1 * p1.transpose() + p2 * p2.transpose() + s * s.transpose());
    Eigen::Vector3d f1, f2, f3, g0, g1, g2;
    for (int k = 0; k < 3; ++k) {
      const double w0 = p0[k], w1 = p1[k], w2 = p2[k];
      const double t0 = w0 + w1, t1 = w0 * w0, t2 = t1 + w1 * t0;
      f1[k] = t0 + w2;
      f2[k] = t2 + w2 * f1[k];
      f3[k] = w0 * t1 + w1 * t2 + w2 * f2[k];
      g0[k] = f2[k] + w0 * (f1[k] + w0);
      g1[k] = f2[k] + w1 * (f1[k] + w1);
      g2[k] = f2[k] + w2 * (f1[k] + w2);
    }
    intg[0] += n.x() * f1.x();
    intg[1] += n.x() * f2.x();
    intg[2] += n.y() * f2.y();
    intg[3] += n.z() * f2.z();
    intg[4] += n.x() * f3.x();
    intg[5] += n.y() * f3.y();
    intg[6] += n.z() * f3.z();
    intg[7] += n.x() * (p0.y() * g0.x() + p1.y() * g1.x() + p2.y() * g2.x());
    intg[8] += n.y() * (p0.z() * g0.y() + p1.z() * g1.y() + p2.z() * g2.y());
    intg[9] += n.z() * (p0.x() * g0.z() + p1.x() * g1.z() + p2.x() * g2.z());
  }
  const double mult[10] = {1. / 6,  1. / 24, 1. / 24,  1. / 24,  1. / 60,
                           1. / 60, 1. / 60, 1. / 120, 1. / 120, 1. / 120};
  for (int i = 0; i < 10; ++i) intg[i] *= mult[i];
  mp.volume = intg[0];
  if (mp.area > 0) mp.surface_centroid = ref + area_moment / mp.area;
  if (mp.volume != 0) {
    const Eigen::Vector3d c(intg[1] / mp.volume, intg[2] / mp.volume, intg[3] / mp.volume);
    mp.volume_centroid = ref + c;
    if (solid) {
      Eigen::Matrix3d I;
      I(0, 0) = intg[5] + intg[6] - mp.volume * (c.y() * c.y() + c.z() * c.z());
      I(1, 1) = intg[4] + intg[6] - mp.volume * (c.z() * c.z() + c.x() * c.x());
      I(2, 2) = intg[4] + intg[5] - mp.volume * (c.x() * c.x() + c.y() * c.y());
      I(0, 1) = I(1, 0) = -(intg[7] - mp.volume * c.x() * c.y());
      I(1, 2) = I(2, 1) = -(intg[8] - mp.volume * c.y() * c.z());
      I(0, 2) = I(2, 0) = -(intg[9] - mp.volume * c.z() * c.x());
      mp.inertia = I;
    }
  }
  if (!solid && mp.area > 0) {
    // Surface "inertia" about the surface centroid: tr(S) 1 - S with S the second moment.
    const Eigen::Vector3d c = area_moment / mp.area;
    const Eigen::Matrix3d S = area_second - mp.area * c * c.transpose();
    mp.inertia = S.trace() * Eigen::Matrix3d::Identity() - S;
  }
  return mp;
}

}  // namespace trigrasp::meshes

#include "planning/internal/contact_jacobians.h"

#include <cmath>
#include <variant>

#include "meshes/primitives.h"

namespace trigrasp::planning::internal {
namespace {

// d n_out / d p (frame P of the primitive, axis z) at a surface point p_P with outward normal
// n_P. Caps and flat faces are planar; round surfaces curve only about the axis (cylinder,
// cone) or in every direction (sphere).
Eigen::Matrix3d OutwardNormalJacobianP(const meshes::Shape& shape, const Eigen::Vector3d& p_P,
                                       const Eigen::Vector3d& n_P) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  if (const auto* s = std::get_if<meshes::Sphere>(&shape)) {
    return (I - n_P * n_P.transpose()) / s->radius;
  }
  if (std::holds_alternative<meshes::Box>(shape)) return Eigen::Matrix3d::Zero();
  // Cylinder or cone: a cap has n = ±z.
  if (std::abs(n_P.z()) > 1 - 1e-12) return Eigen::Matrix3d::Zero();
  const Eigen::Vector3d radial(p_P.x(), p_P.y(), 0.0);
  const double rho = radial.norm();
  if (rho <= 0) return Eigen::Matrix3d::Zero();
  const Eigen::Vector3d rhat = radial / rho;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  // n = cos(a) rhat + sin(a) z with a constant along the side, and
  // d rhat / dp = (I - z zᵀ - rhat rhatᵀ) / rho; cos(a) = n . rhat.
  return n_P.dot(rhat) * (I - z * z.transpose() - rhat * rhat.transpose()) / rho;
}

}  // namespace

Eigen::Matrix3d InwardNormalJacobian(const meshes::ObjectModel& object, const meshes::RayHit& hit) {
  if (hit.triangle < 0) {
    const std::optional<meshes::Primitive>& prim = object.analytic();
    if (!prim) return Eigen::Matrix3d::Zero();
    const Eigen::Matrix3d R = prim->X_OP.linear();
    const Eigen::Vector3d p_P = prim->X_OP.inverse() * hit.p_OH;
    const Eigen::Vector3d n_P = R.transpose() * hit.smooth_normal;
    return -R * OutwardNormalJacobianP(prim->shape, p_P, n_P) * R.transpose();
  }
  const meshes::MeshRayCaster& caster = object.ray_caster();
  const meshes::TriangleMesh& mesh = caster.mesh();
  const int t = hit.triangle;
  const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(0, t));
  const Eigen::Vector3d e1 = Eigen::Vector3d(mesh.vertices.col(mesh.triangles(1, t))) - a;
  const Eigen::Vector3d e2 = Eigen::Vector3d(mesh.vertices.col(mesh.triangles(2, t))) - a;
  // Corner normals (unit, see MeshRayCaster::SmoothNormal) and their unnormalised blend m.
  const Eigen::Vector3d N0 = caster.SmoothNormal(t, Eigen::Vector2d(0, 0));
  const Eigen::Vector3d N1 = caster.SmoothNormal(t, Eigen::Vector2d(1, 0));
  const Eigen::Vector3d N2 = caster.SmoothNormal(t, Eigen::Vector2d(0, 1));
  const double u = hit.barycentric.x(), v = hit.barycentric.y();
  const Eigen::Vector3d m = (1 - u - v) * N0 + u * N1 + v * N2;
  const double len = m.norm();
  Eigen::Matrix2d G;
  G << e1.dot(e1), e1.dot(e2), e2.dot(e1), e2.dot(e2);
  const double det = G.determinant();
  if (!(len > 0) || !(std::abs(det) > 1e-30)) return Eigen::Matrix3d::Zero();
  // d(u, v) = G^-1 [e1 e2]ᵀ dp for dp in the triangle's plane.
  Eigen::Matrix<double, 3, 2> E;
  E << e1, e2;
  const Eigen::Matrix<double, 2, 3> duv_dp = G.inverse() * E.transpose();
  Eigen::Matrix<double, 3, 2> dm_duv;
  dm_duv << N1 - N0, N2 - N0;
  const Eigen::Vector3d n = m / len;
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
  return -(P / len) * dm_duv * duv_dp;
}

void ComputePreformContactJacobians(const meshes::ObjectModel& object,
                                    const taxonomy::Preform& preform,
                                    const taxonomy::PreformVector& theta,
                                    const taxonomy::PreformContacts& contacts,
                                    PreformContactJacobians* out) {
  preform.ContactPointJacobians(theta, contacts, &out->dp_dtheta);
  for (int i = 0; i < contacts.count; ++i) {
    out->dn_dtheta[i].noalias() =
        InwardNormalJacobian(object, contacts.contacts[i].hit) * out->dp_dtheta[i];
  }
}

}  // namespace trigrasp::planning::internal

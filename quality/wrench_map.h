#pragma once
/// @file
/// The contract's wrench map (§2) of one contact, written once for any scalar type: double in the
/// quality library, an autodiff scalar where an optimiser needs its derivatives
/// (opt/internal/wrench_jet.cc). Tangent basis t1 = normalize(n x e_k), e_k the axis of smallest
/// |n_k| (lowest k on ties, chosen on the values: piecewise constant), t2 = n x t1; edge forces
/// f_j = n + mu (cos(2 pi j/m) t1 + sin(2 pi j/m) t2); wrenches [f; (p - c) x f / rho], with
/// +-gamma n / rho added to the moment for the soft finger.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "quality/contact.h"

namespace trigrasp::quality {

/// @brief The edge angles of a linearised cone: cos_table[j] = cos(2 pi j/m), sin_table[j] =
/// sin(2 pi j/m), j = 0..m-1. O(m).
void ConeAngleTable(int m, double* cos_table, double* sin_table);

/// @brief The contract tangent basis of a normal n (not checked: a zero vector gives zeros) for
/// any scalar type; `axis` receives k.
template <typename Scalar>
void TangentBasisOf(const Eigen::Matrix<Scalar, 3, 1>& n, Eigen::Matrix<Scalar, 3, 1>* t1,
                    Eigen::Matrix<Scalar, 3, 1>* t2, int* axis) {
  using std::abs;
  using std::sqrt;
  // e_k: the axis of smallest |n_k|, lowest k on ties (strict comparison keeps the first).
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (abs(n[i]) < abs(n[k])) k = i;
  }
  const Eigen::Matrix<Scalar, 3, 1> u = n.cross(Eigen::Matrix<Scalar, 3, 1>::Unit(k));
  const Scalar z = u.squaredNorm();  // the arithmetic of Eigen's normalized()
  *t1 = z > Scalar(0) ? Eigen::Matrix<Scalar, 3, 1>(u / sqrt(z)) : u;
  *t2 = n.cross(*t1);
  *axis = k;
}

/// @brief The wrench points of one contact (point p, inward unit normal n, object frame) under
/// `options` (model, mu, m, gamma) and `frame` (c, rho): calls sink(column, f, tau) for each of
/// the WrenchesPerContact(options) columns, in the order ContactWrenches writes them (soft finger:
/// +gamma then -gamma per edge). The angle tables hold ConeAngleTable(m) (unused when
/// frictionless). O(m), no allocation.
template <typename Scalar, typename Sink>
void ForEachContactWrench(const Eigen::Matrix<Scalar, 3, 1>& p,
                          const Eigen::Matrix<Scalar, 3, 1>& n, const QualityOptions& options,
                          const WrenchFrame& frame, const double* cos_table,
                          const double* sin_table, Sink&& sink) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const Vec3 r = p - frame.center.template cast<Scalar>();
  const double inv_rho = 1.0 / frame.torque_scale;
  if (options.model == ContactModel::kFrictionless) {
    sink(0, n, Vec3(r.cross(n) * inv_rho));
    return;
  }
  Vec3 t1, t2;
  int axis = 0;
  TangentBasisOf(n, &t1, &t2, &axis);
  const int m = options.cone_edges;
  const double mu = options.friction;
  const bool soft = options.model == ContactModel::kSoftFinger;
  const Vec3 torsion = (options.torsional_friction * inv_rho) * n;
  const Vec3 mt1 = mu * t1, mt2 = mu * t2;
  // tau = r x f / rho = (r x n + c r x mu t1 + s r x mu t2) / rho
  const Vec3 rn = r.cross(n) * inv_rho, r1 = r.cross(mt1) * inv_rho, r2 = r.cross(mt2) * inv_rho;
  for (int j = 0; j < m; ++j) {
    const double cj = cos_table[j], sj = sin_table[j];
    const Vec3 f = n + cj * mt1 + sj * mt2;
    const Vec3 tau = rn + cj * r1 + sj * r2;
    if (soft) {
      sink(2 * j, f, Vec3(tau + torsion));
      sink(2 * j + 1, f, Vec3(tau - torsion));
    } else {
      sink(j, f, tau);
    }
  }
}

}  // namespace trigrasp::quality

#include "quality/grasp_wrench_space.h"

#include <Eigen/SVD>
#include <cmath>

#include "quality/friction_cone.h"
#include "quality/internal/wrenches.h"

namespace trigrasp::quality {

int WrenchesPerContact(const QualityOptions& options) {
  switch (options.model) {
    case ContactModel::kFrictionless:
      return 1;
    case ContactModel::kPointWithFriction:
      return options.cone_edges;
    case ContactModel::kSoftFinger:
      return 2 * options.cone_edges;
  }
  return 0;
}

namespace internal {

void ConeAngleTable(int m, double* cos_table, double* sin_table) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  for (int j = 0; j < m; ++j) {
    const double a = kTwoPi * j / m;
    cos_table[j] = std::cos(a);
    sin_table[j] = std::sin(a);
  }
}

void ContactWrenchesWithTable(const Contact& contact, const QualityOptions& options,
                              const WrenchFrame& frame, const double* cos_table,
                              const double* sin_table,
                              Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> out) {
  const Eigen::Vector3d& n = contact.nhat_OC;
  const Eigen::Vector3d r = contact.p_OC - frame.center;
  const double inv_rho = 1.0 / frame.torque_scale;
  if (options.model == ContactModel::kFrictionless) {
    out.col(0).head<3>() = n;
    out.col(0).tail<3>() = r.cross(n) * inv_rho;
    return;
  }
  const TangentBasis basis = ComputeTangentBasis(n);
  const int m = options.cone_edges;
  const double mu = options.friction;
  const bool soft = options.model == ContactModel::kSoftFinger;
  const Eigen::Vector3d torsion = options.torsional_friction * inv_rho * n;
  const Eigen::Vector3d mt1 = mu * basis.t1, mt2 = mu * basis.t2;
  // tau = r x f / rho = (r x n + c r x mu t1 + s r x mu t2) / rho
  const Eigen::Vector3d rn = r.cross(n) * inv_rho, r1 = r.cross(mt1) * inv_rho,
                        r2 = r.cross(mt2) * inv_rho;
  for (int j = 0; j < m; ++j) {
    const double cj = cos_table[j], sj = sin_table[j];
    const Eigen::Vector3d f = n + cj * mt1 + sj * mt2;
    const Eigen::Vector3d tau = rn + cj * r1 + sj * r2;
    if (soft) {
      out.col(2 * j).head<3>() = f;
      out.col(2 * j).tail<3>() = tau + torsion;
      out.col(2 * j + 1).head<3>() = f;
      out.col(2 * j + 1).tail<3>() = tau - torsion;
    } else {
      out.col(j).head<3>() = f;
      out.col(j).tail<3>() = tau;
    }
  }
}

}  // namespace internal

void ContactWrenches(const Contact& contact, const QualityOptions& options,
                     const WrenchFrame& frame,
                     Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> out) {
  const int m = options.model == ContactModel::kFrictionless ? 0 : options.cone_edges;
  Eigen::VectorXd cos_table(m), sin_table(m);
  internal::ConeAngleTable(m, cos_table.data(), sin_table.data());
  internal::ContactWrenchesWithTable(contact, options, frame, cos_table.data(), sin_table.data(),
                                     out);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> GraspWrenchPoints(const std::vector<Contact>& contacts,
                                                           const QualityOptions& options,
                                                           const WrenchFrame& frame) {
  const int per = WrenchesPerContact(options);
  Eigen::Matrix<double, 6, Eigen::Dynamic> w(6, per * static_cast<int>(contacts.size()));
  for (size_t i = 0; i < contacts.size(); ++i) {
    ContactWrenches(contacts[i], options, frame, w.middleCols(per * static_cast<int>(i), per));
  }
  return w;
}

int AffineRank(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches) {
  if (wrenches.cols() < 2) return 0;
  const Eigen::Matrix<double, 6, 1> mean = wrenches.rowwise().mean();
  const Eigen::Matrix<double, 6, Eigen::Dynamic> v = wrenches.colwise() - mean;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(v);
  const auto& sv = svd.singularValues();
  if (sv.size() == 0 || !(sv[0] > 0.0)) return 0;
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i) {
    if (sv[i] >= 1e-9 * sv[0]) ++rank;
  }
  return rank;
}

}  // namespace trigrasp::quality

#include "quality/grasp_wrench_space.h"

#include <Eigen/SVD>
#include <cmath>

#include "quality/friction_cone.h"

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

void ContactWrenches(const Contact& contact, const QualityOptions& options,
                     const WrenchFrame& frame,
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
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const bool soft = options.model == ContactModel::kSoftFinger;
  const Eigen::Vector3d torsion = options.torsional_friction * inv_rho * n;
  for (int j = 0; j < m; ++j) {
    const double a = kTwoPi * j / m;
    const Eigen::Vector3d f = n + mu * (std::cos(a) * basis.t1 + std::sin(a) * basis.t2);
    const Eigen::Vector3d tau = r.cross(f) * inv_rho;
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

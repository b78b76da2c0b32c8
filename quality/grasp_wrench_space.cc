#include "quality/grasp_wrench_space.h"

#include <Eigen/SVD>
#include <cmath>

#include "quality/internal/wrenches.h"
#include "quality/wrench_map.h"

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

void ConeAngleTable(int m, double* cos_table, double* sin_table) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  for (int j = 0; j < m; ++j) {
    const double a = kTwoPi * j / m;
    cos_table[j] = std::cos(a);
    sin_table[j] = std::sin(a);
  }
}

namespace internal {

void ContactWrenchesWithTable(const Contact& contact, const QualityOptions& options,
                              const WrenchFrame& frame, const double* cos_table,
                              const double* sin_table,
                              Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> out) {
  ForEachContactWrench(contact.p_OC, contact.nhat_OC, options, frame, cos_table, sin_table,
                       [&out](int col, const Eigen::Vector3d& f, const Eigen::Vector3d& tau) {
                         out.col(col).head<3>() = f;
                         out.col(col).tail<3>() = tau;
                       });
}

}  // namespace internal

void ContactWrenches(const Contact& contact, const QualityOptions& options,
                     const WrenchFrame& frame,
                     Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> out) {
  const int m = options.model == ContactModel::kFrictionless ? 0 : options.cone_edges;
  Eigen::VectorXd cos_table(m), sin_table(m);
  ConeAngleTable(m, cos_table.data(), sin_table.data());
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

#include "quality/grasp_wrench_space.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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

double EpsilonUpperBound(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches,
                         const std::vector<std::vector<int>>& facets) {
  double bound = std::numeric_limits<double>::infinity();
  if (wrenches.cols() == 0) return bound;
  // Outward: away from the points' mean, which lies inside their hull (O may lie on the plane).
  const Wrench mean = wrenches.rowwise().mean();
  for (const std::vector<int>& f : facets) {
    for (int k : f) {
      if (k < 0 || k >= wrenches.cols()) {
        throw std::invalid_argument("EpsilonUpperBound: wrench index " + std::to_string(k) +
                                    " outside [0, " + std::to_string(wrenches.cols()) + ")");
      }
    }
    if (f.size() < 6) continue;
    // The normal: the least right singular vector of the edges from the first point.
    Eigen::Matrix<double, Eigen::Dynamic, 6> edges(f.size() - 1, 6);
    for (size_t r = 1; r < f.size(); ++r) {
      edges.row(static_cast<Eigen::Index>(r - 1)) =
          (wrenches.col(f[r]) - wrenches.col(f[0])).transpose();
    }
    const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 6>> svd(edges,
                                                                         Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    if (!(sv[0] > 0.0) || sv[4] < 1e-9 * sv[0]) continue;  // the points span no hyperplane
    Wrench u = svd.matrixV().col(5);
    if (u.dot(wrenches.col(f[0]) - mean) < 0.0) u = -u;
    bound = std::min(bound, (u.transpose() * wrenches).maxCoeff());
  }
  return bound;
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

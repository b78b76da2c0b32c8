#include "opt/internal/wrench_jet.h"

#include <Eigen/Geometry>
#include <cmath>

#include "math/skew.h"

namespace trigrasp::opt::internal {
void ContactWrenchJets(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                       const WrenchSettings& settings, std::vector<WrenchJet>* jets) {
  const int m = settings.cone_edges;
  if (static_cast<int>(jets->size()) < m) jets->resize(m);
  // Axis of smallest |n_k|, lowest k on ties (contract §2).
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(n[i]) < std::abs(n[k])) k = i;
  }
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
  const Eigen::Vector3d u = n.cross(e);
  const double u_norm = u.norm();
  const Eigen::Vector3d t1 = u / u_norm;
  const Eigen::Vector3d t2 = n.cross(t1);
  // d t1 / d n = (I − t1 t1ᵀ)/|u| · d u/d n, with u = n × e = −[e]× n.
  const Eigen::Matrix3d dt1_dn =
      (Eigen::Matrix3d::Identity() - t1 * t1.transpose()) / u_norm * (-math::Skew(e));
  // t2 = n × t1 → d t2/d n = −[t1]× + [n]× d t1/d n.
  const Eigen::Matrix3d dt2_dn = -math::Skew(t1) + math::Skew(n) * dt1_dn;
  const Eigen::Vector3d r = p - settings.center;
  const double inv_rho = 1.0 / settings.torque_scale;
  const double mu = settings.friction;
  for (int j = 0; j < m; ++j) {
    const double a = 2.0 * M_PI * j / m;
    const double ca = std::cos(a), sa = std::sin(a);
    const Eigen::Vector3d f = n + mu * (ca * t1 + sa * t2);
    const Eigen::Matrix3d df_dn = Eigen::Matrix3d::Identity() + mu * (ca * dt1_dn + sa * dt2_dn);
    WrenchJet& jet = (*jets)[j];
    jet.w.head<3>() = f;
    jet.w.tail<3>() = r.cross(f) * inv_rho;
    jet.dw_dp.topRows<3>().setZero();
    jet.dw_dp.bottomRows<3>() = -math::Skew(f) * inv_rho;  // d(r × f)/d r = −[f]×
    jet.dw_dn.topRows<3>() = df_dn;
    jet.dw_dn.bottomRows<3>() = math::Skew(r) * df_dn * inv_rho;
  }
}

}  // namespace trigrasp::opt::internal

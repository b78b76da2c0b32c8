#include "opt/internal/wrench_jet.h"

#include <array>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/AutoDiff>

#include "quality/contact.h"
#include "quality/wrench_map.h"

namespace trigrasp::opt::internal {
namespace {

// Value and gradient with respect to (p, n) in R^6: fixed size, so no allocation.
using Jet6 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>;
using JetVector3 = Eigen::Matrix<Jet6, 3, 1>;

}  // namespace

void ContactWrenchJets(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                       const WrenchSettings& settings, std::vector<WrenchJet>* jets) {
  const int m = settings.cone_edges;
  if (m < 1 || m > kMaxJetConeEdges) {
    throw std::invalid_argument("WrenchSettings.cone_edges: " + std::to_string(m) +
                                " is not in 1.." + std::to_string(kMaxJetConeEdges));
  }
  if (static_cast<int>(jets->size()) < m) jets->resize(m);
  // The contract's map itself (quality/wrench_map.h), differentiated: seed d/dp_i and d/dn_i.
  JetVector3 p_jet, n_jet;
  for (int i = 0; i < 3; ++i) {
    p_jet[i] = Jet6(p[i], 6, i);
    n_jet[i] = Jet6(n[i], 6, 3 + i);
  }
  quality::QualityOptions options;
  options.friction = settings.friction;
  options.cone_edges = m;
  options.model = quality::ContactModel::kPointWithFriction;
  quality::WrenchFrame frame;
  frame.center = settings.center;
  frame.torque_scale = settings.torque_scale;
  std::array<double, kMaxJetConeEdges> cos_table, sin_table;
  quality::ConeAngleTable(m, cos_table.data(), sin_table.data());
  quality::ForEachContactWrench(
      p_jet, n_jet, options, frame, cos_table.data(), sin_table.data(),
      [jets](int j, const JetVector3& f, const JetVector3& tau) {
        WrenchJet& jet = (*jets)[j];
        for (int i = 0; i < 3; ++i) {
          jet.w[i] = f[i].value();
          jet.w[3 + i] = tau[i].value();
          jet.dw_dp.row(i) = f[i].derivatives().head<3>().transpose();
          jet.dw_dn.row(i) = f[i].derivatives().tail<3>().transpose();
          jet.dw_dp.row(3 + i) = tau[i].derivatives().head<3>().transpose();
          jet.dw_dn.row(3 + i) = tau[i].derivatives().tail<3>().transpose();
        }
      });
}

}  // namespace trigrasp::opt::internal

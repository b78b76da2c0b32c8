#pragma once
// Contact wrenches of the contract (§2) together with their first derivatives with respect to
// the contact point and normal: the quality library's wrench map (quality/wrench_map.h) evaluated
// on forward-mode autodiff scalars. The Ipopt stage needs the wrench points themselves (not only
// J) and their Jacobians.

#include <Eigen/Core>
#include <vector>

namespace trigrasp::opt::internal {

/// Largest cone ContactWrenchJets linearises (its angle tables live on the stack).
inline constexpr int kMaxJetConeEdges = 64;

/// Settings of the linearised point-with-friction contact model (contract §2).
struct WrenchSettings {
  double friction = 0.5;  ///< Coulomb coefficient μ ≥ 0.
  int cone_edges = 8;     ///< m edges of the linearised cone, 3..kMaxJetConeEdges.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< Object reference point c.
  double torque_scale = 1.0;                         ///< ρ > 0.
};

/// Derivatives of one wrench point w ∈ R^6 with respect to the contact point p and normal n.
struct WrenchJet {
  Eigen::Matrix<double, 6, 1> w;
  Eigen::Matrix<double, 6, 3> dw_dp;
  Eigen::Matrix<double, 6, 3> dw_dn;
};

/// The m wrench points of the contact (p, n) (n unit, pointing into the object) and their
/// derivatives, written to jets[0..m-1] (resized when too small; no allocation once sized).
/// Tangent basis exactly as the contract: t1 = normalize(n × e_k) with e_k the axis of smallest
/// |n_k| (lowest k on ties), t2 = n × t1; f_j = n + μ (cos(2πj/m) t1 + sin(2πj/m) t2);
/// w_j = [f_j; (p − c) × f_j / ρ]. The axis choice k is piecewise constant, so the derivative is
/// that of the current branch; n is differentiated as a free 3-vector (not kept unit).
/// @throws std::invalid_argument when cone_edges is not in 1..kMaxJetConeEdges.
void ContactWrenchJets(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                       const WrenchSettings& settings, std::vector<WrenchJet>* jets);

}  // namespace trigrasp::opt::internal

#pragma once
// The ray-shooting margin NLP (design.md, "The Ipopt NLP"), independent of any solver:
//   variables  x = (z, λ ∈ R^N, t),  z = the problem's own parameters (θ, wrist pose, joints, ...)
//   maximise   t,  0 ≤ t ≤ t_max
//   subject to Σ_k λ_k w_k(z) = P(z) + t (O − P(z)),  Σ_k λ_k = 1,  λ ≥ 0,
//              g_lower ≤ g(z) ≤ g_upper  (reachability, collision, ... supplied by the problem),
// where w_k are the contact wrench points of contract §2 and P is their mean. At a solution
// t = s/d of contract §3 for the contacts at z: force closure ⇔ t > 1 and J = t − 1.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "opt/internal/wrench_jet.h"

namespace trigrasp::opt {

/// One contact as a differentiable function of the parameters z.
struct ContactJet {
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();      ///< Contact point (object frame).
  Eigen::Vector3d nhat_OC = Eigen::Vector3d::UnitZ();  ///< Unit normal into the object.
  Eigen::MatrixXd dp_dz;                               ///< 3 × num_params.
  Eigen::MatrixXd dn_dz;                               ///< 3 × num_params.
};

/// A smooth parametrisation of the contacts plus side constraints g(z).
class MarginProblem {
 public:
  virtual ~MarginProblem() = default;
  /// Number of parameters z.
  virtual int num_params() const = 0;
  /// Number of contacts (each gives cone_edges wrench points).
  virtual int num_contacts() const = 0;
  /// Number of side constraints g(z).
  virtual int num_constraints() const = 0;
  /// Bounds on z (use ±1e19 for none, Ipopt's convention for infinity).
  virtual void GetBounds(Eigen::VectorXd* z_lower, Eigen::VectorXd* z_upper) const = 0;
  /// Bounds on g (equal for equalities).
  virtual void GetConstraintBounds(Eigen::VectorXd* g_lower, Eigen::VectorXd* g_upper) const = 0;
  /// Contacts with their Jacobians, g(z) and dg/dz (num_constraints × num_params) at z.
  /// Returns false when z cannot be evaluated (e.g. a finger ray misses the object); the solver
  /// then backtracks. Buffers arrive sized from the previous call.
  virtual bool Evaluate(const Eigen::VectorXd& z, std::vector<ContactJet>* contacts,
                        Eigen::VectorXd* g, Eigen::MatrixXd* dg_dz) = 0;
};

/// Settings of the margin NLP.
struct MarginSettings {
  internal::WrenchSettings wrench;  ///< Contact model, c and ρ.
  double t_max = 100.0;             ///< Cap on t (t = s/d → ∞ as P → O); J ≤ t_max − 1.
  /// Added to the z–z block of the Lagrangian Hessian (whose exact second derivatives of the
  /// contact map and of the kinematics are not formed: a Gauss–Newton-type Hessian that keeps the
  /// exact λ–z and t–z cross terms of the bilinear ray constraint). Units of 1/z².
  double proximal_weight = 1e-3;
  int max_iterations = 40;             ///< Ipopt max_iter.
  double tolerance = 1e-7;             ///< Ipopt tol.
  double constraint_tolerance = 1e-7;  ///< Ipopt constr_viol_tol (metres for reach rows).
  double time_limit_s = 1.0;           ///< Wall-clock budget, checked every iteration.
};

/// Values of the NLP functions at x = (z, λ, t), for derivative checks and diagnostics.
struct MarginEvaluation {
  Eigen::VectorXd constraints;  ///< (6 + 1 + num_constraints).
  Eigen::MatrixXd jacobian;     ///< (6 + 1 + num_constraints) × (num_params + N + 1), dense.
};

/// Evaluates the constraint vector [ray (6); Σλ − 1... as Σλ (1); g] and its dense Jacobian at
/// x = (z, λ, t), exactly as the Ipopt backend does. Returns false when the problem cannot be
/// evaluated at z.
bool EvaluateMarginNlp(MarginProblem* problem, const MarginSettings& settings,
                       const Eigen::VectorXd& x, MarginEvaluation* out);

}  // namespace trigrasp::opt

#pragma once
// The ray-shooting margin NLP (design.md, "The Ipopt NLP"), independent of any solver. With z the
// problem's own parameters (wrist pose, joints, ...), w_k(z) the contact wrench points of
// contract §2 and P their mean, one of
//   ray parameter (design.md): x = (z, λ, t), maximise log t (or t), t_min ≤ t ≤ t_max,
//              Σ_k λ_k w_k = P + t (O − P),  Σ_k λ_k = 1,  λ ≥ 0;
//   gauge:     x = (z, μ), minimise φ = Σ_k μ_k,  Σ_k μ_k (w_k − P) = O − P,  μ ≥ 0;
//   envelope:  x = z, maximise J_normalized(z) of contract §3, the ray-shooting LP solved at every
//              point (quality::RayShoot) with its envelope gradient (the LP's exit facet);
// plus g_lower ≤ g(z) ≤ g_upper (reachability, collision, ... supplied by the problem). At a
// solution t = 1/φ = s/d of contract §3 for the contacts at z: force closure ⇔ t > 1, J = t − 1.

#include <Eigen/Core>
#include <functional>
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

/// How the ray-shooting LP enters the NLP (both give t = s/d of contract §3 at a solution).
enum class MarginFormulation {
  /// design.md: variables (λ, t), Σ λ_k w_k = P + t (O − P), Σλ = 1, λ ≥ 0, maximise log t.
  kRayParameter,
  /// The gauge form (μ = λ/t): Σ μ_k (w_k − P) = O − P, μ ≥ 0, minimise φ = Σμ = 1/t.
  /// No t and no simplex row; φ stays finite as P → O; μ + ε·1 stays feasible (Σ(w_k − P) = 0),
  /// which gives a strictly interior warm start.
  kGauge,
  /// Variables z only: maximise J_normalized (bounded in [−1, 1], continuous, same argmax as J)
  /// by the LP at each point, gradient dJn/dz = Σ_i ∂Jn/∂(p_i, n_i) ∂(p_i, n_i)/∂z (the LP's
  /// sensitivity at its exit facet, quality::RayShoot with_gradient). Smallest KKT system; the
  /// Hessian is proximal_weight on the diagonal or limited-memory.
  kEnvelope,
};

/// Lagrangian Hessian the Ipopt backend uses.
enum class MarginHessian {
  /// The exact second derivatives of the ray rows' bilinear terms (λ–z, t–z) and of the
  /// objective, plus proximal_weight on the z diagonal (the contact map's and the side rows'
  /// curvature are not formed: a Gauss–Newton-type Hessian).
  kGaussNewton,
  /// Ipopt's limited-memory quasi-Newton approximation (hessian_approximation limited-memory).
  kLimitedMemory,
};

/// Ipopt's barrier-parameter update (mu_strategy, and mu_oracle for the adaptive ones).
enum class MarginMuStrategy {
  kAdaptive,         ///< adaptive, quality-function oracle (Ipopt's default oracle).
  kAdaptiveProbing,  ///< adaptive, Mehrotra's probing heuristic (one extra solve).
  kAdaptiveLoqo,     ///< adaptive, LOQO's formula (no extra solve).
  kMonotone,         ///< Fiacco–McCormick (monotone).
};

/// Settings of the margin NLP.
struct MarginSettings {
  MarginFormulation formulation = MarginFormulation::kGauge;
  internal::WrenchSettings wrench;  ///< Contact model, c and ρ.
  /// Maximise log t (same argmax as t, J and J_normalized; its curvature σ/t² enters the
  /// Hessian and damps the pull of very large t) instead of t itself.
  bool log_objective = true;
  double t_min = 1e-3;  ///< Lower bound of t (log t needs t > 0).
  /// Start from the ray-shooting solution at z0 (t0 by bisection on NNLS feasibility, start
  /// t = 0.9 t0 with λ = 0.9 λ(t0) + 0.1/N, strictly inside the simplex) instead of t = t_min,
  /// λ = 1/N.
  bool warm_start_lp = true;
  double t_max = 100.0;  ///< Cap on t (t = s/d → ∞ as P → O); J ≤ t_max − 1.
  /// Added to the z–z block of the Lagrangian Hessian (whose exact second derivatives of the
  /// contact map and of the kinematics are not formed: a Gauss–Newton-type Hessian that keeps the
  /// exact λ–z and t–z cross terms of the bilinear ray constraint). Units of 1/z².
  double proximal_weight = 1e-3;
  /// Gauge form: added to the μ–μ diagonal (the exact one is zero), a damping of μ steps.
  double proximal_weight_mu = 1e-2;
  int max_iterations = 40;             ///< Ipopt max_iter.
  double tolerance = 1e-7;             ///< Ipopt tol.
  double constraint_tolerance = 1e-7;  ///< Ipopt constr_viol_tol (metres for reach rows).
  double time_limit_s = 1.0;           ///< Wall-clock budget, checked every iteration.
  MarginHessian hessian = MarginHessian::kGaussNewton;
  MarginMuStrategy mu_strategy = MarginMuStrategy::kAdaptive;
  /// Ipopt mu_init: a warm start near a local optimum wants a small barrier parameter (Ipopt's
  /// default 0.1 pushes the iterate far into the interior first).
  double mu_init = 0.1;
  /// Ipopt mu_max (adaptive strategies): the adaptive update may not raise μ above this.
  double mu_max = 1e5;
  double acceptable_tolerance = 1e-2;  ///< Ipopt acceptable_tol.
  /// An iterate counts as feasible when no constraint (ray rows and side rows, in their own
  /// units) is violated by more than this; the best feasible iterate is kept (Ipopt's last one
  /// may be worse).
  double feasibility_tolerance = 1e-5;
  int acceptable_iterations = 3;  ///< Ipopt acceptable_iter.
  /// Checked after every iteration: true ends the solve (User_Requested_Stop) with the current
  /// iterate, e.g. when the caller's evaluation budget is used up. Empty = never.
  std::function<bool()> stop;
  int print_level = 0;  ///< Ipopt print_level; > 0 only for debugging (prints).
};

/// Values of the NLP functions at x = (z, λ, t), for derivative checks and diagnostics.
struct MarginEvaluation {
  Eigen::VectorXd constraints;  ///< 6 (+1) + num_constraints.
  Eigen::MatrixXd jacobian;     ///< rows × (num_params + N (+1)), dense.
  double objective = 0;         ///< The minimised objective (log t / t / Σμ / −J_normalized).
  Eigen::VectorXd objective_gradient;  ///< Its gradient w.r.t. x.
};

/// Evaluates the constraint vector [ray rows (6); Σλ (1, ray-parameter form only); g] and its
/// dense Jacobian, and the objective with its gradient, at x = (z, λ, t) (ray parameter),
/// x = (z, μ) (gauge) or x = z (envelope), exactly as the Ipopt backend does. Returns false when
/// the problem cannot be evaluated at z.
bool EvaluateMarginNlp(MarginProblem* problem, const MarginSettings& settings,
                       const Eigen::VectorXd& x, MarginEvaluation* out);

}  // namespace trigrasp::opt

#pragma once
// Shared evaluation of the margin NLP (opt/margin_nlp.h) at x = (z, λ, t), used by the Ipopt
// TNLP and by EvaluateMarginNlp (tests, diagnostics). Caches the last x.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "opt/margin_nlp.h"
#include "quality/ray_shooting.h"

namespace trigrasp::opt::internal {

class MarginCore {
 public:
  MarginCore(MarginProblem* problem, const MarginSettings& settings);

  int num_params() const { return nz_; }
  /// Multiplier variables λ / μ (0 for the envelope form).
  int num_wrenches() const { return envelope_ ? 0 : nw_; }
  bool gauge() const { return gauge_; }
  bool envelope() const { return envelope_; }
  /// z, then λ (or μ), then t for the ray-parameter formulation; z alone for the envelope form.
  int num_variables() const { return envelope_ ? nz_ : nz_ + nw_ + (gauge_ ? 0 : 1); }
  /// 6 ray rows and the Σλ = 1 row (ray-parameter formulation), then the problem's rows.
  int num_constraints() const { return first_problem_row() + ng_; }
  int first_problem_row() const { return envelope_ ? 0 : 6 + (gauge_ ? 0 : 1); }
  /// Nonzeros of the constraint Jacobian in the order of JacobianStructure/JacobianValues.
  int jacobian_nonzeros() const {
    return envelope_ ? ng_ * nz_ : 6 * num_variables() + (gauge_ ? 0 : nw_) + ng_ * nz_;
  }
  /// Nonzeros of the lower-triangular Lagrangian Hessian (z diagonal, λ–z, and t–z, t–t).
  int hessian_nonzeros() const {
    return envelope_ ? nz_ : nz_ + nw_ * nz_ + (gauge_ ? nw_ : nz_ + 1);
  }

  /// Evaluates the problem at x (num_variables) unless x equals the cached point.
  /// Returns false when the problem cannot be evaluated there.
  bool Update(const double* x);
  /// The envelope form's LP at the cached contacts.
  bool UpdateEnvelope();

  void Constraints(double* g) const;
  void JacobianStructure(int* rows, int* cols) const;
  void JacobianValues(double* values) const;
  void HessianStructure(int* rows, int* cols) const;
  /// Objective: Σμ (gauge), −log t or −t (ray parameter).
  double Objective() const;
  /// Objective gradient (num_variables).
  void ObjectiveGradient(double* grad) const;
  /// t = s/d at the current point: t, or 1/Σμ.
  double margin_t() const;
  /// Lower-triangular Lagrangian Hessian for objective factor σ and constraint multipliers y
  /// (num_constraints); the last entry is the (t, t) term σ/t² of −log t.
  void HessianValues(double sigma, const double* y, double* values) const;

  MarginProblem* problem() const { return problem_; }
  /// Wrench points (6 × N) at the last Update.
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& wrenches() const { return w_; }

 private:
  MarginProblem* problem_;
  MarginSettings settings_;
  int nz_, nc_, ng_, m_, nw_;
  std::vector<double> x_cache_;
  bool cache_valid_ = false;
  bool cache_ok_ = false;
  std::vector<ContactJet> contacts_;
  std::vector<WrenchJet> jets_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> w_;                   // 6 × N wrench points
  std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> dw_dz_;  // N of 6 × nz
  Eigen::Matrix<double, 6, Eigen::Dynamic> dP_dz_;               // 6 × nz
  Eigen::VectorXd z_, lambda_;
  double t_ = 0;
  bool gauge_ = false;
  Eigen::VectorXd coef_;  // c_k of the ray rows Σ c_k w_k = 0
  Eigen::VectorXd g_;
  Eigen::MatrixXd dg_dz_;
  // Envelope form: the LP at z, J_normalized and its gradient w.r.t. z.
  bool envelope_ = false;
  std::unique_ptr<quality::RayShootingWorkspace> workspace_;
  std::vector<quality::Contact> qcontacts_;
  quality::RayShootingResult shot_;
  Eigen::VectorXd dJn_dz_;
};

}  // namespace trigrasp::opt::internal

#pragma once
// Shared evaluation of the margin NLP (opt/margin_nlp.h) at x = (z, λ, t), used by the Ipopt
// TNLP and by EvaluateMarginNlp (tests, diagnostics). Caches the last x.

#include <Eigen/Core>
#include <vector>

#include "opt/margin_nlp.h"

namespace trigrasp::opt::internal {

class MarginCore {
 public:
  MarginCore(MarginProblem* problem, const MarginSettings& settings);

  int num_params() const { return nz_; }
  int num_wrenches() const { return nw_; }
  int num_variables() const { return nz_ + nw_ + 1; }
  int num_constraints() const { return 7 + ng_; }
  /// Nonzeros of the constraint Jacobian in the order of JacobianStructure/JacobianValues.
  int jacobian_nonzeros() const { return 6 * num_variables() + nw_ + ng_ * nz_; }
  /// Nonzeros of the lower-triangular Lagrangian Hessian (z diagonal, λ–z, t–z).
  int hessian_nonzeros() const { return nz_ + nw_ * nz_ + nz_; }

  /// Evaluates the problem at x (num_variables) unless x equals the cached point.
  /// Returns false when the problem cannot be evaluated there.
  bool Update(const double* x);

  void Constraints(double* g) const;
  void JacobianStructure(int* rows, int* cols) const;
  void JacobianValues(double* values) const;
  void HessianStructure(int* rows, int* cols) const;
  /// Lower-triangular values for multipliers y (num_constraints) of the constraints; the
  /// objective (−t) is linear.
  void HessianValues(const double* y, double* values) const;

  MarginProblem* problem() const { return problem_; }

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
  Eigen::VectorXd g_;
  Eigen::MatrixXd dg_dz_;
};

}  // namespace trigrasp::opt::internal

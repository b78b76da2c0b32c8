#pragma once
// NLopt 2.7 (C++ API) behind a plain interface: bound-constrained maximisation of a function of a
// few variables. No NLopt type appears here.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>

namespace trigrasp::opt {

/// Local algorithms the θ stage may use.
enum class NloptAlgorithm {
  kBobyqa,  ///< LN_BOBYQA: derivative-free, quadratic models (default).
  kCobyla,  ///< LN_COBYLA: derivative-free, linear models.
  kSbplx,   ///< LN_SBPLX: derivative-free, Nelder–Mead on subspaces.
  kSlsqp,   ///< LD_SLSQP: sequential quadratic programming with analytic gradients.
};

/// "bobyqa", "cobyla", "sbplx", "slsqp".
std::string_view NloptAlgorithmName(NloptAlgorithm algorithm);

/// Raw outcome of one NLopt run (nlopt::result as an integer: 1 SUCCESS, 2 STOPVAL_REACHED,
/// 3 FTOL_REACHED, 4 XTOL_REACHED, 5 MAXEVAL_REACHED, 6 MAXTIME_REACHED, −1 FAILURE,
/// −2 INVALID_ARGS, −3 OUT_OF_MEMORY, −4 ROUNDOFF_LIMITED, −5 FORCED_STOP).
struct NloptBackendDetails {
  int result_code = 0;
  std::string result_name;
  int evaluations = 0;    ///< Objective calls.
  double best_value = 0;  ///< Best objective value seen.
  std::string message;    ///< Exception text when NLopt threw, else empty.
};

/// Settings of one run.
struct NloptSettings {
  NloptAlgorithm algorithm = NloptAlgorithm::kBobyqa;
  int max_evaluations = 40;
  double xtol_rel = 1e-4;
  double ftol_abs = 1e-5;
  /// Initial step as a fraction of each free variable's range (derivative-free algorithms).
  double initial_step_fraction = 0.15;
};

/// Objective: value at x; fills *grad (same size as x) when grad is not null (only SLSQP asks);
/// sets *stop = true to end the run (time or evaluation budget).
using NloptObjective =
    std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* grad, bool* stop)>;

class NloptBackend {
 public:
  /// Always true in this build (NLopt is a required dependency).
  static bool is_available();
  /// Maximises f within [lower, upper] from *x (clamped into the bounds); on return *x is the
  /// best point seen. Variables with lower == upper are held fixed (NLopt's BOBYQA rejects them).
  /// Catches every NLopt exception and reports it in the details.
  /// @throws std::invalid_argument on size mismatch or lower > upper.
  static NloptBackendDetails Maximize(const NloptObjective& f, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper, const NloptSettings& settings,
                                      Eigen::VectorXd* x);
};

}  // namespace trigrasp::opt

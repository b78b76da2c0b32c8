#pragma once
// Ipopt 3.11 (MUMPS) solver of the margin NLP (opt/margin_nlp.h). No Ipopt type appears here.

#include <Eigen/Core>
#include <string>

#include "opt/margin_nlp.h"

namespace trigrasp::opt {

/// Raw outcome of one Ipopt solve (the `get_backend_details` of the style guide).
struct IpoptBackendDetails {
  /// Ipopt::ApplicationReturnStatus as an integer (0 Solve_Succeeded, 1 Solved_To_Acceptable_Level,
  /// −1 Maximum_Iterations_Exceeded, 5 User_Requested_Stop (our time limit), ...;
  /// IpReturnCodes.inc).
  int application_status = -199;
  std::string status_name;  ///< Readable name of application_status.
  int iterations = 0;       ///< Ipopt iterations.
  std::string message;      ///< Exception text when Ipopt threw, else empty.
};

/// Solution of the margin NLP.
struct MarginSolution {
  bool solved = false;     ///< Ipopt returned a point (any status that produced an iterate).
  Eigen::VectorXd z;       ///< Final parameters.
  Eigen::VectorXd lambda;  ///< Final λ (ray parameter) or μ (gauge), N entries.
  double t = 0;  ///< Final t = s/d (1/Σμ for the gauge form); the solver's value, never reported.
  double max_constraint_violation = 0;  ///< Largest violation of the side constraints g at z.
  /// The best feasible iterate seen (settings.feasibility_tolerance; lowest objective), empty
  /// when none was feasible, with its objective (−J_normalized, φ or −log t).
  Eigen::VectorXd best_feasible_z;
  double best_feasible_objective = 0;
  IpoptBackendDetails details;
};

/// The Ipopt backend. Ipopt's only linear solver here, MUMPS, is not thread-safe, so solves are
/// serialised by a process-wide mutex inside Solve (answers do not depend on the interleaving).
class IpoptBackend {
 public:
  /// Always true in this build (Ipopt is a required dependency).
  static bool is_available();

  /// Maximises the margin from z0 (the multipliers warm-started from the ray-shooting LP at z0
  /// when settings.warm_start_lp, else λ = 1/N, t = t_min). Catches every Ipopt failure and
  /// reports it in details.
  /// @throws std::invalid_argument when z0 has the wrong size.
  static MarginSolution Solve(MarginProblem* problem, const MarginSettings& settings,
                              const Eigen::VectorXd& z0);
};

}  // namespace trigrasp::opt

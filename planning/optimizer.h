#pragma once
/// @file
/// The optimising planner, `trigrasp plan --planner optimize`: PlanOptimize(request, options).
///
/// A multi-start explorer and two local improvers, scheduled so that more budget always buys
/// at least the answer of less:
///  - explorer — the paper's sampler (rounds over the grasp types; per type a chain of a random
///    variant and θ, then perturbations around the chain's best), every sample one quality
///    evaluation of its ray-cast contacts. A sample is realised on the hand (IK + acceptance)
///    only when its contacts are force closure and their J_normalized beats the best accepted
///    grasp so far (the realised grasp keeps the contacts, so nothing else can improve it);
///    ties of J (a box pinch, J = ∞ on a sphere) are broken by ε, and a tie is realised only
///    while the pool of the best accepted grasps has room or its ε bound
///    (quality::EpsilonUpperBound, from the weakest facets of the ties seen) could rank it in;
///  - `nlopt` stage — BOBYQA over θ from the best accepted grasps, every point realised under
///    the same rule (derivative-free, on the realised grasp);
///  - `ipopt` stage — one NLP over (θ, wrist pose ξ, joints q) maximising the ray-shooting margin
///    (gauge form) under reach, collision, self-collision and table rows with exact first
///    derivatives (planning/internal/grasp_nlp.h), warm-started from the best accepted grasps;
///    its solution counts only when the acceptance check accepts it.
/// With a time or evaluation limit the explorer and the improvers share the budget (the
/// improvers at most improve_share of the work) until it is used up; without one the explorer
/// stops after a fixed amount of work and the best grasps are improved once, so the answer does
/// not depend on the machine's speed. The reported quality is recomputed from the final contacts
/// with quality::EvaluateGraspQuality and the grasp re-checked by CheckAcceptance (exact
/// measures).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "opt/ipopt_backend.h"
#include "opt/margin_nlp.h"
#include "opt/nlopt_backend.h"
#include "planning/plan_request.h"
#include "planning/plan_result.h"

namespace trigrasp::planning {

/// The optimiser's local improvers (`--stages`); the explorer always runs.
struct OptimizerStages {
  bool nlopt = true;  ///< BOBYQA over θ on the realised grasp.
  bool ipopt = true;  ///< The grasp NLP over (θ, ξ, q).
};

/// "nlopt,ipopt", "nlopt", "ipopt" or "none".
std::string StagesName(const OptimizerStages& stages);

/// @brief Parses a comma list of stage names ("nlopt", "ipopt"), or "none".
/// @throws std::invalid_argument "stages: unknown stage 'X' (nlopt, ipopt, none)".
OptimizerStages ParseStages(std::string_view list);

/// Which stage produced a grasp.
enum class GraspOrigin { kSampler, kNlopt, kIpopt };

/// "sampler", "nlopt", "ipopt".
std::string_view GraspOriginName(GraspOrigin origin);

/// The optimiser's own knobs (the common settings are in the PlanRequest).
struct OptimizerOptions {
  OptimizerStages stages;
  // ---- Explorer (the paper's sampler) ----
  int trials_per_chain = 20;   ///< Samples per chain (the paper's N).
  double perturbation = 0.05;  ///< Perturbation std. dev., fraction of each parameter's range.
  /// Without a limit: the explorer stops after this many quality evaluations once a grasp is
  /// accepted, and after unlimited_max_evaluations in any case.
  int unlimited_evaluations = 300;
  int unlimited_max_evaluations = 800;
  /// Until the answer of a plan without a limit (with a limit, the search then goes on without
  /// it): at most this many realisations of preforms realised by closing (RealizesByClosing; each
  /// costs as much as tens of other samples, since the fingers close in distance-checked steps)
  /// while other grasp types are tried, and unlimited_closing_only_realizations when every type
  /// closes (a hand whose fingers only wrap, FingersOnlyWrap). Their grasps are neither climbed
  /// nor polished: the closing, not θ, decides where they touch. While nothing is accepted a hand
  /// whose every type closes goes on up to unlimited_closing_only_max_realizations (as the
  /// explorer goes on to unlimited_max_evaluations).
  int unlimited_closing_realizations = 4;
  int unlimited_closing_only_realizations = 32;
  int unlimited_closing_only_max_realizations = 256;
  /// Without a limit: how many of the best accepted grasps the improvers start from.
  int unlimited_improvements = 1;
  /// While nothing is accepted (after unlimited_evaluations): the Ipopt stage starts from the
  /// closest rejected realisations (preform, wrist and joints move together, which a hand with
  /// few joints may need to meet its contacts), at most this many of them and this many quality
  /// evaluations in all (with or without a limit; 0 = never).
  int rescue_starts = 8;
  int rescue_max_evaluations = 600;
  // ---- Schedule with a limit ----
  /// Largest share of the work (a deterministic cost estimate: samples, realisations, NLP
  /// evaluations) the improvers may take while the explorer could go on.
  double improve_share = 0.5;
  /// Improvers start only from the best this many accepted grasps.
  int improve_pool = 2;
  // ---- nlopt stage ----
  opt::NloptAlgorithm nlopt_algorithm = opt::NloptAlgorithm::kBobyqa;  ///< Derivative-free.
  int nlopt_evaluations = 20;                                          ///< Evaluations per climb.
  double nlopt_step_fraction = 0.05;  ///< Initial step, fraction of each parameter's range.
  // ---- ipopt stage ----
  /// How the margin enters the NLP (opt/margin_nlp.h): the gauge LP in the variables, or the
  /// envelope of J_normalized.
  opt::MarginFormulation ipopt_formulation = opt::MarginFormulation::kGauge;
  int ipopt_max_iterations = 15;  ///< Ipopt max_iter per solve.
  double ipopt_tolerance = 1e-5;  ///< Ipopt tol.
  opt::MarginHessian ipopt_hessian = opt::MarginHessian::kGaussNewton;
  opt::MarginMuStrategy ipopt_mu_strategy = opt::MarginMuStrategy::kAdaptive;
  /// Active-set refinements after the first solve of a polish.
  int ipopt_refinements = 2;
  /// Collision allowance δ of the NLP rows, as a fraction of acceptance.max_penetration_m (the
  /// rest is the margin for points outside the active set).
  double ipopt_penetration_fraction = 0.5;
  /// Checks every field; on failure writes "field: problem" into *error.
  bool IsValid(std::string* error) const;
};

/// Summary counters (Ceres-style).
struct OptimizerSummary {
  double time_ms = 0;
  double explore_ms = 0;         ///< Explorer (samples and their realisations).
  double nlopt_ms = 0;           ///< nlopt stage.
  double ipopt_ms = 0;           ///< ipopt stage (solves and their acceptance checks).
  long quality_evaluations = 0;  ///< Ray-shooting evaluations of contact sets, every stage.
  long samples = 0;              ///< Explorer samples (ray misses included).
  int chains = 0;                ///< Explorer chains (fresh random θ).
  long realizations = 0;         ///< IK realisations + acceptance checks (explorer and nlopt).
  long ik_iterations = 0;
  int nlopt_runs = 0;
  long nlopt_evaluations = 0;
  int ipopt_polishes = 0;  ///< Polishes started.
  int ipopt_improved = 0;  ///< Polishes whose accepted solution beat their start.
  int ipopt_solves = 0;
  long ipopt_iterations = 0;
  long ipopt_evaluations = 0;
  /// Stage that produced the returned grasp, and (when it is kIpopt) the J_normalized of the
  /// grasp that polish started from.
  std::optional<GraspOrigin> origin;
  double ipopt_start_J_normalized = 0;
  bool time_limit_hit = false;
  bool evaluation_limit_hit = false;
  std::string BriefReport() const;
};

/// One polish of the ipopt stage.
struct IpoptPolish {
  double start_J_normalized = 0;  ///< Of the accepted grasp it started from.
  /// Of its last accepted solution (= start when none was accepted).
  double result_J_normalized = 0;
  bool improved = false;  ///< An accepted solution beat the start (it became a candidate).
  int solves = 0;
  int iterations = 0;
  long evaluations = 0;  ///< Quality evaluations (NLP function evaluations).
  double ms = 0;         ///< Wall time, acceptance checks included.
  double cpu_ms = 0;     ///< CPU time of the planning thread.
  std::string note;      ///< What happened (Ipopt statuses, rejections), in a few words.
};

/// Result of PlanOptimize: the PlanResult every planner returns, with the optimiser's details.
struct OptimizerResult {
  PlanResult plan;  ///< Status, best grasp, contract §7 stats.
  OptimizerSummary summary;
  std::vector<IpoptPolish> polishes;                    ///< Every polish, in order.
  std::vector<opt::NloptBackendDetails> nlopt_details;  ///< Every NLopt run, in order.
  std::vector<opt::IpoptBackendDetails> ipopt_details;  ///< Every Ipopt solve, in order.
  [[nodiscard]] bool is_success() const { return plan.status == PlanStatus::kSuccess; }
  /// Raw return codes of a backend: get_backend_details<opt::IpoptBackend>() or
  /// <opt::NloptBackend>().
  template <typename Backend>
  const auto& get_backend_details() const;
};

template <>
inline const auto& OptimizerResult::get_backend_details<opt::IpoptBackend>() const {
  return ipopt_details;
}
template <>
inline const auto& OptimizerResult::get_backend_details<opt::NloptBackend>() const {
  return nlopt_details;
}

/// @brief Plans `request` with the optimiser.
///
/// Thread-safe: no shared mutable state (Ipopt solves are serialised by opt::IpoptBackend because
/// MUMPS is not re-entrant; answers do not depend on the interleaving). Deterministic per seed
/// when no time limit is given. The Ipopt stage needs the point-with-friction contact model; with
/// another model it is skipped (summary.ipopt_polishes = 0).
/// @throws std::invalid_argument naming the field when the request (PlanRequest::IsValid) is
///   invalid, or "optimizer: <field>: ..." for bad options or more than 64 cone edges.
OptimizerResult PlanOptimize(const PlanRequest& request, const OptimizerOptions& options = {});

}  // namespace trigrasp::planning

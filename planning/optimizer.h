#pragma once
/// @file
/// The optimising planner, `trigrasp plan --planner optimize`: PlanOptimize(request, options).
///
/// Per taxonomy seed (grasp type × preform variant of the object's virtual primitive):
///  1. screening — J_normalized at the preform's central θ and at a few uniform samples;
///  2. NLopt stage — the best seeds maximise J_normalized over θ (contacts by ray casting,
///     quality::RayShoot), derivative-free (BOBYQA by default) or SLSQP with gradients;
///  3. hand stage — the random planner's IK realisation (RealizeGrasp) and the shared
///     acceptance check at θ*; when θ* is not accepted (common on small or round objects: the
///     contact-only optimum spreads the contacts beyond what the fingers span) a hand-aware θ
///     search, BOBYQA on the realised merit (J_normalized when accepted, else a penalty that
///     falls with the relative violation of the acceptance limits); when it is, a short climb of
///     J among the accepted grasps around it. Optionally (off by default) Ipopt restores
///     feasibility over (ξ, q) — reach, facing, collision and table rows, joint limits as bounds
///     — and then the margin NLP maximises t = s/d under the same rows
///     (opt/margin_nlp.h, opt/internal/hand_margin_problem.h);
///  4. the reported grasp's quality is recomputed from its final contacts with
///     quality::EvaluateGraspQuality, and the grasp must pass CheckAcceptance.

#include <string>
#include <utility>
#include <vector>

#include "opt/ipopt_backend.h"
#include "opt/nlopt_backend.h"
#include "planning/plan_request.h"
#include "planning/plan_result.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::planning {

/// The optimiser's own knobs (the common settings are in the PlanRequest). The time and
/// evaluation budgets of the request are split: the θ stage uses at most half of each, the hand
/// stage the rest; no new work starts once the time is up, and Ipopt checks it every iteration.
/// With a time limit the hand stage keeps searching from new starts until it is used up.
struct OptimizerOptions {
  // ---- Stages ----
  bool run_nlopt_stage = true;  ///< Off: the screened θ go to the hand stage directly.
  /// Ipopt feasibility restoration when the IK realisation fails acceptance: the configuration
  /// nearest the (normal-matched) IK solution that meets reach (pads on the surface), facing,
  /// collision and table rows. Off by default: on the benchmark objects it never turned a
  /// rejected seed into the returned grasp, and cost 5-10x the query time. Its rows use the
  /// point-with-friction cone (request.quality.model must be kPointWithFriction).
  bool run_ipopt_stage = false;
  /// Then the Ipopt margin NLP (gauge form) from the feasible point. Off by default: on the
  /// primitives it did not raise J from the feasible point within 25 iterations; the grasp it
  /// returns is used only when it is accepted and better.
  bool run_ipopt_margin = false;
  opt::NloptAlgorithm nlopt_algorithm = opt::NloptAlgorithm::kBobyqa;
  int screening_samples = 3;            ///< Uniform θ samples per seed besides the central θ.
  int nlopt_seeds = 4;                  ///< Seeds (best screened) the NLopt stage optimises.
  int nlopt_evaluations_per_seed = 40;  ///< NLopt max_eval per seed.
  /// Seeds probed per wave of the hand stage (θ* realised: one IK + acceptance each).
  int hand_probe_seeds = 6;
  int hand_stage_seeds = 2;  ///< At most this many accepted probes get the climb of J.
  /// Hand-aware θ search (BOBYQA on the realised merit: IK + acceptance per evaluation) from a
  /// seed's θ* when θ* itself is not accepted; 0 = off.
  int hand_search_evaluations = 40;
  /// The same search from an accepted θ*, climbing J among accepted grasps; 0 = off.
  int hand_improve_evaluations = 12;
  /// BOBYQA's initial step of the hand-aware search, fraction of each parameter's range.
  double hand_search_step_fraction = 0.1;
  int ipopt_max_iterations = 25;  ///< Ipopt max_iter per solve.
  /// Collision allowance δ of the Ipopt rows (below acceptance.max_penetration_m to leave a
  /// margin).
  double ipopt_penetration_allowance_m = 5e-4;
  /// Checks every field; on failure writes "field: problem" into *error.
  bool IsValid(std::string* error) const;
};

/// What happened to one taxonomy seed.
struct SeedOutcome {
  taxonomy::GraspType type = taxonomy::GraspType::kSpherical;
  int variant = 0;
  std::vector<std::pair<std::string, double>> preform;  ///< θ after the NLopt stage (described).
  double screened_J_normalized = -1;     ///< Best J_normalized of the screening samples.
  bool optimized = false;                ///< Went through the NLopt stage.
  double nlopt_J_normalized = -1;        ///< After the NLopt stage (= screened if not optimized).
  opt::NloptBackendDetails nlopt;        ///< Raw NLopt outcome (when optimized).
  bool hand_stage = false;               ///< Went through the hand stage.
  opt::NloptBackendDetails hand_search;  ///< Raw NLopt outcome of the hand-aware θ search.
  bool ik_reachable = false;             ///< IK put every pad within max_reach_error_m.
  double ik_max_residual_m = 0;
  bool ipopt_run = false;
  opt::IpoptBackendDetails ipopt;  ///< Raw Ipopt outcome (when ipopt_run).
  double final_J = -1;             ///< Quality library J of the seed's best grasp (hand stage).
  bool accepted = false;           ///< The seed produced an accepted grasp.
  std::string reason;              ///< Why not accepted (or which stage won).
};

/// Summary counters (Ceres-style).
struct OptimizerSummary {
  double time_ms = 0;
  double nlopt_stage_ms = 0;     ///< Screening + NLopt.
  double hand_stage_ms = 0;      ///< IK + Ipopt + acceptance.
  long quality_evaluations = 0;  ///< quality::RayShoot calls (screening + NLopt + checks).
  long nlopt_evaluations = 0;
  long ipopt_iterations = 0;
  long ik_iterations = 0;
  long realizations = 0;    ///< IK realisations (+ acceptance checks) of the hand-aware search.
  int seeds_total = 0;      ///< Seeds (type × variant) screened.
  int seeds_optimized = 0;  ///< Seeds through the NLopt stage.
  int ipopt_solves = 0;
  bool time_limit_hit = false;
  bool evaluation_limit_hit = false;
  std::string BriefReport() const;
};

/// Result of PlanOptimize: the PlanResult every planner returns, with the optimiser's details.
struct OptimizerResult {
  PlanResult plan;                 ///< Status, best grasp, contract §7 stats.
  std::vector<SeedOutcome> seeds;  ///< Every seed screened, in screening order.
  OptimizerSummary summary;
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
/// when the time limit does not bind.
/// @throws std::invalid_argument naming the field when the request (PlanRequest::IsValid) is
///   invalid, or "optimizer: <field>: ..." for bad options, more than 64 cone edges, or the Ipopt
///   stage with a contact model other than point with friction.
OptimizerResult PlanOptimize(const PlanRequest& request, const OptimizerOptions& options = {});

}  // namespace trigrasp::planning

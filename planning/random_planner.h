#pragma once
/// @file
/// The paper's random re-sampling planner (§3.2, Steps 1-6), `trigrasp plan --planner random`.
///
/// For each pass (round) over the grasp types, for each type (Step 6 order): pick one of the
/// type's preform variants and a uniformly random theta within its bounds (Step 2), cast the
/// finger rays onto the object (Step 3) and test force closure / J with ray shooting (Step 4).
/// If the contacts are not force closure, or J < j_threshold, or the hand cannot realise them
/// (IK + acceptance), perturb theta slightly — Gaussian, perturbation x each parameter's range,
/// around the best-scoring theta of this chain — and retry, up to trials_per_type evaluations
/// (Step 5); then the next type. The first accepted grasp with J >= j_threshold ends the search;
/// if only accepted grasps with 0 < J < j_threshold were found when the search ends, the best of
/// them is returned (still a success: it passes the acceptance check). Rounds repeat while the
/// evaluation / time budget lasts, up to max_rounds.
///
/// Deterministic per seed (std::mt19937_64) unless the time limit cuts the search.

#include <string>

#include "kinematics/inverse_kinematics.h"
#include "planning/plan_request.h"
#include "planning/plan_result.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning {

/// IkOptions with stall_decrease = kinematics::kIkStallDecrease, the rest default.
inline kinematics::IkOptions StallStoppingIk() {
  kinematics::IkOptions ik;
  ik.stall_decrease = kinematics::kIkStallDecrease;
  return ik;
}

/// The random planner's own knobs (the common settings are in the PlanRequest).
struct RandomPlannerOptions {
  int trials_per_type = 20;  ///< N: evaluations per type and round (Step 5), >= 1.
  int max_rounds = 10;       ///< passes over the types (fresh random theta each), >= 1.
  /// Standard deviation of the perturbation, as a fraction of each parameter's range, in (0, 1].
  double perturbation = 0.05;
  /// "Too marginal" below this J (Step 5); accepted grasps below it are kept as a fallback.
  double j_threshold = 0.1;
  /// Inverse kinematics per candidate; a start stops when it stalls (IkOptions::stall_decrease):
  /// only the final pose of a candidate matters here, not the path of a local search.
  kinematics::IkOptions ik = StallStoppingIk();
  /// Without a time limit: at most this many realisations by closing (RealizesByClosing; each
  /// costs as much as tens of other samples) per grasp asked for (PlanRequest::num_grasps) while
  /// other grasp types are tried, and closing_only_realizations_per_grasp when every type closes
  /// (FingersOnlyWrap). A type whose allowance is spent is not sampled again.
  int closing_realizations_per_grasp = 8;
  int closing_only_realizations_per_grasp = 32;
  taxonomy::PreformOptions preform;  ///< ray margin, palm clearance.
  /// Checks every field; on failure writes the field name into *error.
  bool IsValid(std::string* error) const;
};

/// @brief Plans `request` with the random re-sampling planner.
/// @throws std::invalid_argument naming the field when the request (PlanRequest::IsValid) is
///   invalid, or "random planner: <field> ..." for bad options.
PlanResult PlanRandom(const PlanRequest& request, const RandomPlannerOptions& options = {});

}  // namespace trigrasp::planning

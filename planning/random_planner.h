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

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "kinematics/inverse_kinematics.h"
#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "planning/acceptance.h"
#include "planning/virtual_primitive.h"
#include "quality/contact.h"
#include "taxonomy/grasp_type.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning {

/// Options of PlanRandom.
struct RandomPlannerOptions {
  /// Grasp types to try, in order; empty: taxonomy::AllowedGraspTypes of the virtual primitive
  /// (Table 2).
  std::vector<taxonomy::GraspType> grasp_types;
  int trials_per_type = 20;  ///< N: evaluations per type and round (Step 5), >= 1.
  int max_rounds = 10;       ///< passes over the types (fresh random theta each), >= 1.
  /// Standard deviation of the perturbation, as a fraction of each parameter's range, in (0, 1].
  double perturbation = 0.05;
  /// "Too marginal" below this J (Step 5); accepted grasps below it are kept as a fallback.
  double j_threshold = 0.1;
  double time_limit_ms = 0;          ///< wall-time budget, 0 = none.
  long max_evaluations = 0;          ///< budget of quality evaluations, 0 = none.
  std::uint64_t seed = 1;            ///< std::mt19937_64 seed.
  quality::QualityOptions quality;   ///< friction, cone edges, contact model.
  AcceptanceOptions acceptance;      ///< tolerances, table.
  kinematics::IkOptions ik;          ///< inverse kinematics per candidate.
  taxonomy::PreformOptions preform;  ///< ray margin, palm clearance.
  /// Called (on the calling thread) each time the best accepted grasp improves: the anytime
  /// trace. Empty = not called.
  std::function<void(const PlanProgress&)> on_improvement;
  /// Checks every field; on failure writes the field name into *error.
  bool IsValid(std::string* error) const;
};

/// @brief Plans a grasp of `object` with the random re-sampling planner.
/// @param[in] virtual_primitive the primitive enclosing the object (Step 1), object frame:
///   object.analytic() for a primitive object, else meshes::FitPrimitive(object).best.
/// @throws std::invalid_argument on bad options (naming the field) or a grasp type that Table 2
///   does not allow for the primitive.
PlanResult PlanRandom(const meshes::ObjectModel& object, const meshes::Primitive& virtual_primitive,
                      const kinematics::HandModel& hand, const RandomPlannerOptions& options);

}  // namespace trigrasp::planning

#pragma once
/// @file
/// The request of a plan: what to grasp with which hand, and the settings both planners share
/// (quality, acceptance, budget, seed, progress callback). Built by MakePlanRequest, validated in
/// one place (PlanRequest::IsValid, which every planner calls first).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "planning/acceptance.h"
#include "planning/grasp_set.h"
#include "planning/plan_result.h"
#include "quality/contact.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::planning {

/// How much work a plan may do. The planners stop starting new work once either is used up.
struct Budget {
  /// Wall-clock budget of the whole query [ms], 0 = no limit: what the caller already spent on it
  /// (spent_ms) counts, so a command given 300 ms is done in about 300 ms.
  double time_limit_ms = 0;
  /// Wall time the caller already spent on this query before Plan() (loading the object and the
  /// hand, fitting the virtual primitive) [ms]. Plan() gives the planner what remains of
  /// time_limit_ms; the planners called directly ignore it.
  double spent_ms = 0;
  /// Budget of quality evaluations (ray-shooting calls, whichever stage makes them), 0 = no limit.
  long max_evaluations = 0;
  /// Checks every field; on failure writes "field: problem" into *error.
  bool IsValid(std::string* error) const;
};

/// @brief Everything a planner needs besides its own knobs. The object and the hand are not
/// owned: they must outlive the request (and any plan of it); models are immutable, so one pair
/// may serve requests on several threads.
struct PlanRequest {
  const meshes::ObjectModel* object = nullptr;  ///< The object to grasp (its own frame).
  /// The primitive enclosing the object (paper Step 1), object frame: FitVirtualPrimitive.
  meshes::Primitive virtual_primitive;
  double fit_score = 1.0;  ///< Its fit score (1 for an analytic object).
  const kinematics::HandModel* hand = nullptr;
  /// Grasp types to try, in order; empty: Table 2 for the virtual primitive. Every one must be
  /// allowed for it (taxonomy::IsAllowed).
  std::vector<taxonomy::GraspType> grasp_types;
  quality::QualityOptions quality;  ///< Friction, cone edges, contact model (contract §2).
  /// Tolerances; `table` with `z_table` for an object resting on a table (MakePlanRequest sets
  /// z_table to the object's lowest point). The planners choose exact_penetration themselves
  /// (exact for every reported grasp).
  AcceptanceOptions acceptance;
  Budget budget;
  std::uint64_t seed = 1;  ///< Random stream of the planner; same seed, same answer.
  /// K: how many accepted grasps to return (a grasp set, best first; planning/grasp_set.h). With
  /// K > 1 the planners keep searching after the first good grasp, until they hold K or their
  /// budget ends (the random planner: max_rounds per requested grasp).
  int num_grasps = 1;
  DiversityOptions diversity;  ///< When two grasps of the set count as the same one.
  /// Called (on the planning thread) each time the best accepted grasp improves: the anytime
  /// trace. Empty = not called.
  std::function<void(const PlanProgress&)> on_progress;

  /// @brief Checks every field: object and hand given, fit_score finite, quality, acceptance and
  /// budget valid, grasp types allowed for the virtual primitive. On failure writes "field:
  /// problem" into *error (quality and budget fields by their own name, e.g. "friction: ...",
  /// acceptance fields as "acceptance.<field> ...", grasp types as "grasp_types: ...").
  bool IsValid(std::string* error) const;

  /// grasp_types, or Table 2 for the virtual primitive when it is empty.
  std::vector<taxonomy::GraspType> GraspTypesToTry() const;
};

/// @brief The request for `object` and `hand` with default settings: the virtual primitive and
/// its fit score from FitVirtualPrimitive, acceptance.z_table at the object's lowest point, and
/// `grasp_types` checked against Table 2.
/// @throws std::invalid_argument "object '<source>': ..." when the object cannot be fitted (e.g.
///   a flat mesh), and "grasp_types: <type> is not allowed for the object's primitive (<shape>,
///   paper Table 2)" for a type the primitive does not allow.
PlanRequest MakePlanRequest(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                            std::vector<taxonomy::GraspType> grasp_types = {});

}  // namespace trigrasp::planning

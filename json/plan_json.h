#pragma once
/// @file
/// JSON form of `trigrasp plan` (contract §7), shared by the CLI and the Python module.

#include <nlohmann/json.hpp>
#include <string>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "planning/plan_request.h"
#include "planning/plan_result.h"
#include "planning/planner.h"

namespace trigrasp::json {

/// The contract §6 primitive block: {"primitive", "dimensions", "pose", "fit_score"}.
nlohmann::json PlanPrimitiveToJson(const meshes::Primitive& primitive, double fit_score);

/// A pose as {"position": [3], "quaternion": [w, x, y, z]} (unit, w >= 0).
nlohmann::json PoseToJson(const Eigen::Isometry3d& X);

/// The contract §7 `grasp` block: type, preform, wrist_pose, joints (every URDF joint, mimic
/// ones included, from hand.JointValues(q)), contacts, quality, max_penetration_m,
/// max_reach_error_m.
nlohmann::json PlannedGraspToJson(const planning::PlannedGrasp& grasp,
                                  const kinematics::HandModel& hand);

/// @brief The contract §7 `settings` block of a plan: friction, cone_edges, seed,
/// time_limit_ms and max_evaluations (null when 0), table (with z_table when set), grasp_types
/// (the ones tried: PlanRequest::GraspTypesToTry), and the chosen planner's knobs (random:
/// trials_per_type, max_rounds, perturbation, j_threshold; optimize: stages ("nlopt,ipopt",
/// planning::StagesName), nlopt_algorithm).
nlohmann::json PlanSettingsToJson(const planning::PlanRequest& request,
                                  const planning::PlannerOptions& options);

/// @brief The whole contract §7 document of a plan: status, message, object (source, center,
/// torque_scale, the request's virtual primitive with its fit score), hand (PlanHandName) and
/// hand_files (HandFilesJson, json/hand_record.h), planner, settings
/// (PlanSettingsToJson), grasp (null when none), stats (time_ms = load_ms + fit_ms + plan_ms,
/// the scope of the time limit; quality_evaluations, solver_iterations, seeds_tried).
/// With a grasp set (request.num_grasps > 1, or `grasp_set` true) also "grasps": every grasp of
/// the set, best first ("grasp" is its first, null when empty), and settings num_grasps,
/// diversity_min_position_m, diversity_min_angle_deg.
/// @param[in] hand_source the name or path the hand was loaded from ("" = the hand's own name):
///   a bundled name is kept, a path is made absolute, so the plan loads its hand anywhere.
nlohmann::json PlanToJson(const planning::PlanRequest& request,
                          const planning::PlannerOptions& options,
                          const planning::PlanResult& result, const std::string& hand_source = "",
                          bool grasp_set = false);

}  // namespace trigrasp::json

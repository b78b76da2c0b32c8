#pragma once
/// @file
/// JSON form of `trigrasp plan` (contract §7), shared by the CLI and the Python module.

#include <nlohmann/json.hpp>
#include <string>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "planning/acceptance.h"

namespace trigrasp::json {

/// What the plan JSON says about the run besides the result itself.
struct PlanJsonContext {
  std::string hand_name;        ///< `hand` (the --hand argument, e.g. "barrett8").
  std::string planner;          ///< `planner`: "optimize" or "random".
  nlohmann::json settings;      ///< `settings` (friction, cone_edges, seed, ...), as given.
  meshes::Primitive primitive;  ///< the virtual primitive the preforms used (object frame).
  double fit_score = 1.0;       ///< its fit score (1 for an analytic primitive object).
};

/// The contract §6 primitive block: {"primitive", "dimensions", "pose", "fit_score"}.
nlohmann::json PlanPrimitiveToJson(const meshes::Primitive& primitive, double fit_score);

/// A pose as {"position": [3], "quaternion": [w, x, y, z]} (unit, w >= 0).
nlohmann::json PoseToJson(const Eigen::Isometry3d& X);

/// The contract §7 `grasp` block: type, preform, wrist_pose, joints (every URDF joint, mimic
/// ones included, from hand.JointValues(q)), contacts, quality, max_penetration_m,
/// max_reach_error_m.
nlohmann::json PlannedGraspToJson(const planning::PlannedGrasp& grasp,
                                  const kinematics::HandModel& hand);

/// The whole contract §7 document: status, message, object, hand, planner, settings, grasp (null
/// when none), stats.
nlohmann::json PlanResultToJson(const planning::PlanResult& result,
                                const meshes::ObjectModel& object,
                                const kinematics::HandModel& hand, const PlanJsonContext& context);

}  // namespace trigrasp::json

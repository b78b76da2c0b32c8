#pragma once
/// @file
/// A dataset grasp file (dataset/grasp_file.h) as a plan document (contract §7 with "grasps"),
/// so the viewer page and other plan readers show a dataset's grasp set.

#include <nlohmann/json.hpp>

#include "dataset/grasp_file.h"

namespace trigrasp::json {

/// @brief {"status", "message", "object": {"source", "scale", "center", "torque_scale"}, "hand",
/// "planner", "settings" (the file's settings), "grasp" (the first grasp or null), "grasps":
/// [every grasp as contract §7 `grasp`: type, preform, wrist_pose, joints by name, contacts,
/// quality (J +inf as null), max_penetration_m, max_reach_error_m, and "physics": {"held",
/// "failed_phase" (null when held), "max_push_held_g"} when the file has verdicts], "stats"}.
nlohmann::json GraspFileToJson(const dataset::GraspFile& file);

}  // namespace trigrasp::json

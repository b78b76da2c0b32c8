#pragma once
// JSON for the physics validation (`trigrasp validate`, the Python module): reading the parts of
// a plan (contract §7) that the replay needs, and writing a ValidationResult.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "physics/grasp_validation.h"

namespace trigrasp::json {

/// What a plan JSON gives the replay.
struct PlanForValidation {
  std::string object_source;  ///< object.source as written in the plan.
  std::string hand;           ///< hand name or description path.
  std::string status;         ///< plan status ("success", ...).
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();  ///< grasp.wrist_pose.
  std::vector<std::pair<std::string, double>> joints;      ///< grasp.joints, file order.
};

/// @brief Reads object.source, hand, grasp.wrist_pose (position, quaternion [w,x,y,z], unit within
/// 1e-6 and then normalised) and grasp.joints from a plan.
/// @param[in] what names the plan in messages (its path).
/// @throws std::invalid_argument naming `what` and the missing or bad field; also when the plan
///   has no grasp (status other than success without a `grasp`).
PlanForValidation ParsePlanForValidation(const nlohmann::json& plan, const std::string& what);

/// @brief Joint vector (HandModel::joint_names() order) from named values: every movable joint
/// must be given exactly once, and no other name.
/// @throws std::invalid_argument naming `what` and the joint.
Eigen::VectorXd JointVectorFromNames(const kinematics::HandModel& hand,
                                     const std::vector<std::pair<std::string, double>>& joints,
                                     const std::string& what);

/// {"held", "failed_phase" (null when held), "initial_penetration_m", "initial_contacts",
///  "phases": [{"phase", "held", "max_displacement_m", "max_rotation_deg", "final_displacement_m",
///  "final_contacts"}], "simulated_time_s", "warnings"}.
nlohmann::json ValidationResultToJson(const physics::ValidationResult& result);

/// The replay settings as JSON (SI units; angles in degrees with a _deg suffix).
nlohmann::json ValidationOptionsToJson(const physics::ValidationOptions& options);

/// {"source", "collision", "shapes", "inertia"} of a physics object.
nlohmann::json PhysicsObjectToJson(const physics::PhysicsObject& object);

}  // namespace trigrasp::json

#pragma once
/// @file
/// JSON form of hand kinematics (`trigrasp fk`, contract §4), shared by the CLI and Python.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>

#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"

namespace trigrasp::json {

/// Independent variables q from a JSON object {joint_name: value} (radians / metres).
/// Any movable URDF joint may be named. Independent joints set their q directly; a coupled
/// (mimic) joint given without its master sets the master through the coupling; a coupled joint
/// given together with its master must agree with it (1e-9). Joints not given are 0.
/// @throws std::invalid_argument naming the joint: not an object, unknown name, non-number,
///   contradicting coupled values, or a value (given or implied through a coupling) outside its
///   URDF limits (1e-9 slack).
Eigen::VectorXd ParseHandJoints(const kinematics::HandModel& hand, const nlohmann::json& joints);

/// {joint_name: value} for every movable URDF joint (mimic ones included) at q.
nlohmann::json HandJointsJson(const kinematics::HandModel& hand, const Eigen::VectorXd& q);

/// {"position": [3], "quaternion": [w, x, y, z]} with w >= 0.
nlohmann::json HandPoseJson(const Eigen::Isometry3d& X);

/// The `trigrasp fk` document for FK data of `hand` (contract §4), all in the hand base frame
/// (the URDF root link): {"hand", "root_link", "joints": {every joint}, "links": {name:
/// {"position", "quaternion"}}, "pads": {pad: {"finger", "link", "position", "normal"}}}.
nlohmann::json HandFkJson(const kinematics::HandModel& hand, const kinematics::HandData& data);

}  // namespace trigrasp::json

#pragma once
/// @file
/// Planned grasps as dataset records: the same fields the plan JSON has (contract §7), with the
/// joints by URDF name.

#include <Eigen/Geometry>

#include "dataset/grasp_file.h"
#include "kinematics/hand_model.h"
#include "planning/plan_result.h"

namespace trigrasp::dataset {

/// [w, x, y, z] of a pose's rotation, normalised, with w >= 0 (the sign the plan JSON uses).
Eigen::Vector4d QuaternionWxyz(const Eigen::Isometry3d& X);

/// @brief The record of a planned grasp: type name, preform, wrist pose, every movable joint's
/// value (hand.JointValues(grasp.q), in hand.joint_names() order, mimic joints included),
/// contacts, quality and acceptance residuals; no physics verdict.
/// @throws std::invalid_argument when grasp.q does not have hand.num_dofs() values.
GraspRecord MakeGraspRecord(const planning::PlannedGrasp& grasp, const kinematics::HandModel& hand);

}  // namespace trigrasp::dataset

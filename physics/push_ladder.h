#pragma once
/// @file
/// The push ladder: the largest external push a grasp holds in every direction, from the levels
/// 0.5, 1, 2, 3, 5, 8 g (object mass x g), besides the protocol's own verdict.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "kinematics/hand_model.h"
#include "physics/grasp_validation.h"
#include "physics/physics_object.h"

namespace trigrasp::physics {

/// The ladder's push levels [g], ascending.
const std::vector<double>& PushLadderLevels();

/// Outcome of a ladder.
struct PushLadderResult {
  /// The protocol's verdict: ValidateGrasp with the given options (1 g by default).
  bool held = false;
  Phase failed_phase = Phase::kInitialPenetration;  ///< Of that replay, when !held.
  /// Largest level held in all six directions [g]; 0 when not even the lowest one is.
  double max_push_held_g = 0;
  int replays = 0;  ///< Replays made (push loads tried, the protocol's included).
};

/// @brief Replays the grasp at the protocol's push (options.push_acceleration), then finds the
/// largest ladder level held by bisection over the levels above it (when held) or below it (when
/// dropped), each level a replay with push_acceleration = level x 9.81 m/s^2 and every other
/// option unchanged (GraspReplay: the model is compiled and the settle stage run once). Bisection
/// assumes that a grasp holding a push also holds every smaller one (levels above a failing one are
/// not tried): at most 4 replays (2 for a grasp the protocol drops) instead of 6.
/// @throws what ValidateGrasp throws.
PushLadderResult RunPushLadder(const kinematics::HandModel& hand, const PhysicsObject& object,
                               const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& joint_values,
                               const ValidationOptions& options = {});

}  // namespace trigrasp::physics

#pragma once
// HandData: per-query scratch and results of forward kinematics for one HandModel.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "kinematics/hand_model.h"

namespace trigrasp::kinematics {

/// Kinematic state of one pad in the hand frame H, with its Jacobians w.r.t. q.
struct PadKinematics {
  Eigen::Vector3d p_HP = Eigen::Vector3d::Zero();      ///< Pad point in H [m].
  Eigen::Vector3d nhat_HP = Eigen::Vector3d::UnitZ();  ///< Outward unit normal in H.
  DofJacobian Jp_q;  ///< d p_HP / d q (3 x num_dofs) [m/rad or m/m].
  DofJacobian Jn_q;  ///< d nhat_HP / d q (3 x num_dofs).
};

/// Per-query data sized from a HandModel (one per thread). ForwardKinematics fills it; no member
/// is reallocated after construction.
struct HandData {
  /// Sizes every buffer for `model` (num_links poses, num_joints values, num_pads pads with
  /// num_dofs Jacobians).
  explicit HandData(const HandModel& model);

  int num_dofs = 0;                     ///< num_dofs of the model this data was sized for.
  DofVector q;                          ///< Independent variables of the last FK call.
  std::vector<double> joint_values;     ///< Every movable joint's value (num_joints).
  std::vector<Eigen::Isometry3d> X_HL;  ///< Pose of each link frame in the hand frame H.
  /// Joint axis (unit) and a point on it, in H, of each movable joint (num_joints).
  std::vector<Eigen::Vector3d> axis_H;
  std::vector<Eigen::Vector3d> origin_H;
  std::vector<PadKinematics> pads;  ///< Every pad (num_pads), indexed by PadId.
  bool jacobians_valid = false;     ///< True when the last FK call computed the Jacobians.
};

}  // namespace trigrasp::kinematics

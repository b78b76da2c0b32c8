#pragma once
// Forward kinematics of every link and pad, with analytic Jacobians of pad positions and normals
// w.r.t. the independent joint variables q and w.r.t. the wrist pose X_OH.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"

namespace trigrasp::kinematics {

/// What ForwardKinematics computes.
enum class FkLevel {
  kPoses,         ///< Link poses, joint axes and pad points/normals only.
  kPadJacobians,  ///< Also the pad Jacobians w.r.t. q (default).
};

/// Forward kinematics in the hand frame H (the URDF root link frame): link poses, pads, and
/// (for kPadJacobians) d p_HP / dq and d nhat_HP / dq of every pad. No allocation.
/// Complexity O(num_links + kNumPads * depth).
/// @param[in] q independent variables, size num_dofs (need not be within limits). Any contiguous
///   vector binds without a copy (Eigen::VectorXd, DofVector, a segment of a larger vector).
/// @param[out] data sized for `model`.
/// @throws std::invalid_argument if q.size() != model.num_dofs() or data was sized for another
///   hand.
void ForwardKinematics(const HandModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       HandData* data, FkLevel level = FkLevel::kPadJacobians);

/// The pad Jacobians of FkLevel::kPadJacobians from the poses in `data` (filled by
/// ForwardKinematics at any level): FK at kPoses followed by this equals FK at kPadJacobians, so a
/// caller that needs the Jacobians of only some configurations computes them for those. No
/// allocation.
/// @throws std::invalid_argument if data is null or was sized for another hand.
void PadJacobians(const HandModel& model, HandData* data);

/// Wrist-pose twist parametrisation used by every wrist Jacobian of this library:
/// xi = [dt; dphi] in R^6, both in the object frame O, acting as
///   X_OH(xi) = { R = Exp(dphi) * R_OH,  t = t_OH + dt },
/// i.e. dt translates the hand origin and dphi (rotation vector) rotates the hand about its own
/// origin, axes in O. For a point fixed in the hand, p_O = t_OH + R_OH p_H:
///   d p_O / d xi = [ I, -[p_O - t_OH]x ],  d n_O / d xi = [ 0, -[n_O]x ].
/// ApplyWristTwist implements exactly this update.
Eigen::Isometry3d ApplyWristTwist(const Eigen::Isometry3d& X_OH,
                                  const Eigen::Matrix<double, 6, 1>& xi);

/// A pad in the object frame O with Jacobians w.r.t. q and the wrist twist xi.
struct PadInObject {
  Eigen::Vector3d p_OP = Eigen::Vector3d::Zero();
  Eigen::Vector3d nhat_OP = Eigen::Vector3d::UnitZ();
  DofJacobian Jp_q;                      ///< d p_OP / dq (3 x num_dofs).
  DofJacobian Jn_q;                      ///< d nhat_OP / dq.
  Eigen::Matrix<double, 3, 6> Jp_wrist;  ///< d p_OP / d xi.
  Eigen::Matrix<double, 3, 6> Jn_wrist;  ///< d nhat_OP / d xi.
};

/// Pad `pad` in the object frame for wrist pose X_OH, from data filled by ForwardKinematics
/// with FkLevel::kPadJacobians. No allocation.
/// @throws std::invalid_argument if `data` holds no Jacobians.
void PadInObjectFrame(const HandModel& model, const HandData& data, const Eigen::Isometry3d& X_OH,
                      PadId pad, PadInObject* out);

/// Jacobian d p_H / dq (3 x num_dofs) of a point fixed in link `link` (given in H as p_H), from
/// data filled by ForwardKinematics (any level). No allocation.
void PointJacobian(const HandModel& model, const HandData& data, int link,
                   const Eigen::Vector3d& p_H, DofJacobian* J);

}  // namespace trigrasp::kinematics

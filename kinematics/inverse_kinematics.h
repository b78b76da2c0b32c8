#pragma once
// Inverse kinematics: put chosen pads on target contact points (object frame), solving the wrist
// pose X_OH and the independent joint variables q within their limits (couplings hold by
// construction, since q are the independent variables).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"

namespace trigrasp::kinematics {

/// Largest number of targets SolveIk accepts (fixed-size solver buffers).
inline constexpr int kMaxIkTargets = 7;

/// One IK target: pad `pad` should sit at p_O (object frame). With n_O, the pad's outward normal
/// should also equal n_O (a unit vector; for a contact, the contract's inward contact normal,
/// which is the direction the pad pushes).
struct IkTarget {
  PadId pad = PadId::kF1Tip;  ///< Any pad of the hand (PadId(i) for HandModel::pads()[i]).
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> n_O;
};

/// Taken LM steps over which IkOptions::stall_decrease is measured.
inline constexpr int kIkStallWindow = 5;
/// A stall threshold for IkOptions::stall_decrease: a relative gain of 1e-9 over kIkStallWindow
/// steps moves a residual of r metres by about 1e-9 r.
inline constexpr double kIkStallDecrease = 1e-9;

/// Options of SolveIk (projected Levenberg-Marquardt on [xi; q], see SolveIk).
struct IkOptions {
  int max_iterations = 60;  ///< LM iterations per start.
  /// Residual weight of a normal error: a unit-vector error e counts as normal_weight_m * e
  /// metres (0.02 m: a 0.005 rad (0.3 deg) misalignment weighs as 0.1 mm).
  double normal_weight_m = 0.02;
  double tolerance_m = 1e-6;  ///< Stop when every point residual is below this [m].
  /// Reachable when every point residual <= reach_tolerance_m and, for targets with a normal,
  /// the angle between normals <= normal_tolerance_rad.
  double reach_tolerance_m = 1e-4;
  double normal_tolerance_rad = 0.035;  ///< 2 degrees.
  double initial_damping = 1e-3;  ///< LM damping lambda relative to the mean diagonal of J^T J.
  /// When > 0, a start also stops once its last kIkStallWindow taken steps together lowered the
  /// cost 0.5 |r|^2 by at most this fraction: it sits at a local minimum, such as normals the pads
  /// cannot all face, that the remaining iterations would barely move (kIkStallDecrease is a
  /// suitable value). The result then differs from running on by round-off-sized amounts only,
  /// but a caller that follows the result continuously (a local optimiser) may take another path.
  /// 0: every start runs until tolerance_m, max_iterations or the damping limit.
  double stall_decrease = 0;
  bool solve_wrist = true;  ///< False: X_OH stays fixed, only q is solved.
  /// Extra starts when the first one fails: q re-drawn uniformly within limits (the wrist keeps
  /// the initial pose), random stream std::mt19937_64(seed).
  int restarts = 0;
  unsigned long long seed = 1;
  /// Checks every field; on failure writes the field name into *error.
  bool IsValid(std::string* error) const;
};

/// Outcome of SolveIk.
struct IkResult {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();  ///< Solved wrist pose.
  Eigen::VectorXd q;                ///< Solved independent variables, within limits.
  double max_residual_m = 0;        ///< Largest pad-to-target distance [m].
  double max_normal_error_rad = 0;  ///< Largest normal angle error (targets with n_O) [rad].
  bool reachable = false;  ///< Verdict per IkOptions::reach_tolerance_m / normal_tolerance_rad.
  int iterations = 0;      ///< LM iterations used (all starts).
};

/// Solves for X_OH and q so the targets' pads reach their points (and normals).
///
/// Method: projected Levenberg-Marquardt on x = [xi (6, wrist twist, see ApplyWristTwist); q],
/// residual r = [p_OP - p_O; normal_weight_m (n_OP - n_O)] per target, step from
/// (J^T J + lambda diag(J^T J)) dx = -J^T r with variables at an active joint limit removed,
/// q clamped to limits. Buffers are fixed-size (kMaxIkTargets, kMaxDofs): no allocation per
/// iteration. `data` is used as scratch and holds the FK of the result on return.
/// @throws std::invalid_argument on a bad option, more than kMaxIkTargets or no targets,
///   q_init of the wrong size, or a non-finite target (naming the field).
IkResult SolveIk(const HandModel& model, const std::vector<IkTarget>& targets,
                 const Eigen::Isometry3d& X_OH_init, const Eigen::VectorXd& q_init,
                 const IkOptions& options, HandData* data);

}  // namespace trigrasp::kinematics

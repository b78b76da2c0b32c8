#pragma once
/// @file
/// What a plan returns: the planned grasp (type, preform, hand pose, contacts and their quality),
/// its status and counters, and the anytime-trace point both planners report.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "kinematics/hand_model.h"
#include "quality/grasp_quality.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::planning {

/// One contact of a planned grasp (object frame O).
struct GraspContact {
  kinematics::PadId pad = kinematics::PadId::kF1Tip;  ///< Pad that touches.
  std::string finger;  ///< Finger name from the hand description, or "palm" (PadFingerName).
  std::string link;    ///< URDF link carrying the pad.
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();      ///< Contact point on the surface [m].
  Eigen::Vector3d nhat_OC = Eigen::Vector3d::UnitZ();  ///< Unit normal INTO the object.
  /// True for a contact the preform placed the pad on; false for a link that touches the object
  /// in the final pose besides them (AddTouchingContacts).
  bool planned = true;
};

/// A planned grasp: type, preform, hand pose, contacts and their quality.
struct PlannedGrasp {
  taxonomy::GraspType type = taxonomy::GraspType::kSpherical;
  /// Preform parameters by name (variant values first, then theta), e.g. {"depth", 0.03}.
  std::vector<std::pair<std::string, double>> preform;
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();  ///< Hand root-link frame in O.
  Eigen::VectorXd q;  ///< Independent joint variables (HandModel::num_dofs).
  std::vector<GraspContact> contacts;
  /// Quality of `contacts` (quality::EvaluateGraspQuality with the object's center and
  /// torque_scale): what `trigrasp quality` returns for them.
  quality::GraspQuality quality;
  double max_penetration_m = 0;  ///< Deepest penetration of any hand link into the object (>= 0).
  double max_reach_error_m = 0;  ///< Largest pad-to-contact distance.
  /// Deepest overlap of two hand links (finger-finger, finger-palm hulls) (>= 0).
  double max_self_penetration_m = 0;
};

/// One point of a planner's anytime trace: the best accepted grasp so far (both planners report
/// it through PlanRequest::on_progress; the benchmarks build time-to-quality figures from it).
struct PlanProgress {
  double time_ms = 0;    ///< Since the plan started.
  long evaluations = 0;  ///< Quality evaluations so far.
  double J = 0;          ///< J of the best accepted grasp (ray-shooting LP, contract §3).
};

/// Outcome of a plan (contract §7 `status`).
enum class PlanStatus {
  kSuccess,         ///< an accepted grasp was found.
  kNoForceClosure,  ///< no force-closure contact set was found.
  kUnreachable,     ///< force-closure contacts were found, but the hand could not realise them.
  kTimeLimit,       ///< the time limit ended the search before any grasp was accepted.
};

/// "success", "no_force_closure", "unreachable", "time_limit".
std::string_view PlanStatusName(PlanStatus status);

/// Counters of one plan (contract §7 `stats`).
struct PlanStats {
  double time_ms = 0;  ///< Wall time of the plan (the planner's search).
  /// Wall time of loading the object and the hand [ms]: set by the caller that loaded them (the
  /// command line, the Python module), 0 otherwise. The JSON's `time_ms` is load + fit + plan.
  double load_ms = 0;
  double fit_ms = 0;  ///< Wall time of fitting the virtual primitive [ms], set like load_ms.
  long quality_evaluations = 0;  ///< Force-closure / J evaluations (ray-shooting calls).
  long solver_iterations = 0;    ///< IK / optimiser iterations.
  int seeds_tried = 0;           ///< Fresh starts (random samples or optimiser seeds).
};

/// Result of a planner.
struct PlanResult {
  PlanStatus status = PlanStatus::kNoForceClosure;
  std::optional<PlannedGrasp> grasp;  ///< Set when status == kSuccess: grasps.front().
  /// The grasp set (PlanRequest::num_grasps at most), best first; empty unless kSuccess.
  std::vector<PlannedGrasp> grasps;
  PlanStats stats;
  std::string message;  ///< Why, in one line (always set; on success a short summary).
};

}  // namespace trigrasp::planning

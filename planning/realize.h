#pragma once
/// @file
/// From preform contacts to a hand configuration (paper: "inverse kinematics of arm and fingers
/// are solved"): the wrist-pose seed, inverse kinematics, and the PlannedGrasp it gives. Shared by
/// the random planner and the optimiser (as its seed).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "kinematics/inverse_kinematics.h"
#include "planning/acceptance.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning {

/// Initial hand configuration for inverse kinematics.
struct IkSeed {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();  ///< Wrist pose seed (object frame).
  Eigen::VectorXd q;                                       ///< taxonomy::NominalJoints(hand, type).
};

/// @brief The IK seed of a preform evaluation: q = taxonomy::NominalJoints(hand, type); X_OH the
/// proper rotation and translation that best map the nominal pads (FK at q) onto the contacts and
/// the palm pad onto taxonomy::PreformRays::p_O_palm (taxonomy::Preform::SeedWristPose).
/// @param[in,out] scratch HandData for `hand`.
IkSeed MakeIkSeed(const kinematics::HandModel& hand, const taxonomy::Preform& preform,
                  const taxonomy::PreformContacts& contacts, kinematics::HandData* scratch);

/// Options of RealizeGrasp.
struct RealizeOptions {
  kinematics::IkOptions ik;  ///< SolveIk options.
  /// First solve with each pad's normal aligned with its contact normal (the pad faces the
  /// surface, so the link does not dig in), then positions only from that solution.
  bool match_normals = true;
  /// Touch refinement rounds (see RealizeGrasp), 0 = pads exactly on the contacts.
  int touch_rounds = 4;
  /// Stop refining when every link touches within this of its contact [m].
  double touch_tolerance_m = 1e-4;
};

/// @brief Solves IK from MakeIkSeed for the preform's pads on the contacts (first with normals,
/// then positions only), then refines: while a pad's link touches its contact elsewhere than at
/// the pad (LinkTouchPoint), the pad target moves by that error and IK runs again. Returns the
/// grasp (type, preform description, X_OH, q, contacts with finger and link names). Quality and the
/// acceptance measures are left for the caller.
/// @param[out] ik the IK result (iterations, residual).
PlannedGrasp RealizeGrasp(const kinematics::HandModel& hand, const taxonomy::Preform& preform,
                          const taxonomy::PreformVector& theta,
                          const taxonomy::PreformContacts& contacts, const RealizeOptions& options,
                          kinematics::HandData* scratch, kinematics::IkResult* ik);

}  // namespace trigrasp::planning

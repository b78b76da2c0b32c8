#pragma once
/// @file
/// From preform contacts to a hand configuration (paper: "inverse kinematics of arm and fingers
/// are solved"): the wrist-pose seed, inverse kinematics, and the PlannedGrasp it gives. Shared by
/// the random planner and the optimiser (as its seed).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <optional>

#include "kinematics/hand_collision.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "kinematics/inverse_kinematics.h"
#include "meshes/object_model.h"
#include "planning/acceptance.h"
#include "quality/ray_shooting.h"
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
  /// CloseFingers: a finger stops closing once a link it moves is within this of the object [m]
  /// (below AcceptanceOptions::max_surface_distance_m, so the link then holds a contact).
  double close_tolerance_m = 2e-4;
  /// CloseFingers: a step may carry a link this much farther than conservative advancement
  /// allows [m]; a step that ends in penetration is rejected. Thinner than any link plus object
  /// wall, so nothing passes through between two checks.
  double close_overshoot_m = 4e-3;
  /// CloseFingers: most conservative-advancement steps per closing joint.
  int close_max_steps = 100;
  /// CloseFingers: asked before every step; true ends the closing where it is (a plan's time
  /// limit). Empty: never.
  std::function<bool()> stop;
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

/// @brief Whether `hand` can only wrap: its joints and wrist have no more freedom than three
/// pad positions take (independent dofs that move a joint + 6 <= 9), so three pads meet three
/// chosen points at isolated poses at best, with nothing left to keep the other links out of the
/// object (the KG-3: one joint per finger, no spread). Its fingers close until they touch instead.
bool FingersOnlyWrap(const kinematics::HandModel& hand);

/// @brief Whether `preform` is realised by closing (RealizeByClosing) rather than by placing
/// every pad on its contact: its contacts include the palm's, or the hand can only wrap
/// (FingersOnlyWrap). A palm held on the object leaves the fingers no freedom to put their tips on
/// chosen points (a finger's links meet the object first), so they wrap instead, the way a power
/// grasp closes.
bool RealizesByClosing(const kinematics::HandModel& hand, const taxonomy::Preform& preform);

/// @brief Closes the fingers on the object with the wrist fixed at X_OH, starting from q: for each
/// finger, each flex joint base to tip whose dof no earlier joint of the finger drives moves that
/// dof in its closing direction (the joint's closing sign through the coupling multiplier) until
/// a link the dof moves comes within options.close_tolerance_m of the object or, with `self`, of
/// a link of another finger or the palm (the pairs `self` checks), or to its limit. Steps start
/// from conservative advancement: the links' signed distances (kinematics::LinkObjectDistance,
/// and `self`'s BoundedDistances) over a bound on the speed of their farthest point. A step may go
/// up to options.close_overshoot_m of travel further (a secant aimed at the touch, where the
/// distances are exact); one that ends in penetration is rejected and brackets the touch (regula
/// falsi), so no link passes through a link or wall thicker than that. A joint closed against the
/// object stays there while the joints after it keep closing (an under-actuated finger wraps).
/// Links that already penetrate when a joint starts do not move it.
/// @param self optional self-collision checker (e.g. MakeAcceptanceSelfChecker), may be null.
/// @param[in,out] scratch HandData for `hand`.
/// @return the closed q (within the limits).
Eigen::VectorXd CloseFingers(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                             const kinematics::SelfCollisionChecker* self,
                             const Eigen::Isometry3d& X_OH, Eigen::VectorXd q,
                             const RealizeOptions& options, kinematics::HandData* scratch);

/// @brief The realisation of a preform by closing (RealizesByClosing): IK from MakeIkSeed towards
/// every contact (which sets the wrist's turn about the palm normal and the spread); a palm contact
/// then gets the palm pad exactly on it with its normal along the contact normal. The hand is
/// backed off along the palm normal while a link the closing does not move (the palm, a knuckle)
/// dips into the object (acceptance then measures the palm pad's distance from its contact),
/// every flex dof opened to its limit, and CloseFingers run (with `self`, may be null). The
/// grasp's contacts are the palm's (planned, when the preform has one) and those of every link that
/// touches (AddTouchingContacts with `acceptance`), so its quality must be evaluated on them, not
/// on the preform's fingertip points.
/// @param[out] ik the IK result of the first step.
PlannedGrasp RealizeByClosing(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                              const kinematics::SelfCollisionChecker* self,
                              const taxonomy::Preform& preform,
                              const taxonomy::PreformVector& theta,
                              const taxonomy::PreformContacts& contacts,
                              const RealizeOptions& options, const AcceptanceOptions& acceptance,
                              kinematics::HandData* scratch, kinematics::IkResult* ik);

/// @brief Ray-shooting force closure and J of a realised grasp's own contacts (at most
/// workspace->max_contacts() of them, in order): what a grasp realised by closing is scored by.
/// Fewer than two contacts are not force closure (the default RayShootingResult).
quality::RayShootingResult ShootGraspContacts(const PlannedGrasp& grasp,
                                              const quality::QualityOptions& options,
                                              const quality::WrenchFrame& frame,
                                              quality::RayShootingWorkspace* workspace);

/// A preform sample scored the way its realisation needs (SampleScore).
struct ScoredSample {
  quality::RayShootingResult rs;       ///< Force closure and J of the scored contacts.
  std::optional<PlannedGrasp> closed;  ///< The grasp realised by closing, for such preforms.
  kinematics::IkResult ik;             ///< The IK of that realisation.
};

/// @brief Scores a preform sample: one realised by closing (RealizesByClosing) is realised first
/// (RealizeByClosing) and scored on what touches (ShootGraspContacts); any other is scored on the
/// preform's contacts, and its realisation (RealizeGrasp, which keeps them) is left to the caller
/// for the samples worth it. The step the random planner and the optimiser's hand stage share.
/// @param[in,out] workspace, scratch per-query buffers.
ScoredSample SampleScore(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                         const kinematics::SelfCollisionChecker& self,
                         const taxonomy::Preform& preform, const taxonomy::PreformVector& theta,
                         const taxonomy::PreformContacts& contacts, const RealizeOptions& realize,
                         const AcceptanceOptions& acceptance,
                         const quality::QualityOptions& quality, const quality::WrenchFrame& frame,
                         quality::RayShootingWorkspace* workspace, kinematics::HandData* scratch);

}  // namespace trigrasp::planning

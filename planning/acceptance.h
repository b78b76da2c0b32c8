#pragma once
/// @file
/// The acceptance check both planners apply to a realised grasp (reach, surface, penetration,
/// table, joint limits, force closure), and the reported quality of a grasp's contacts.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "kinematics/hand_collision.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/plan_result.h"
#include "quality/contact.h"
#include "quality/grasp_quality.h"

namespace trigrasp::planning {

/// Band below a link's deepest support value (along the contact normal) within which hull points
/// count as touching: a flat face of the hull touches as a whole (0.5 mm) [m].
inline constexpr double kTouchBand = 5e-4;

/// @brief Where the link carrying `pad` touches a contact (p_O, inward normal n_O), object frame:
/// of the link's hull vertices and the pad point, those within kTouchBand of the deepest value of
/// n_O . x (the link's extreme points along the normal, the first to meet a surface pushed along
/// n_O), the one closest to p_O. A tilted fingertip touches with its tip corner, a pad aligned
/// with the surface with its pad point. `data` must hold FK of the grasp.
Eigen::Vector3d LinkTouchPoint(const kinematics::HandModel& hand, const kinematics::HandData& data,
                               const Eigen::Isometry3d& X_OH, kinematics::PadId pad,
                               const Eigen::Vector3d& p_O, const Eigen::Vector3d& n_O);

/// Tolerances of the acceptance check (shared by both planners).
struct AcceptanceOptions {
  double max_reach_error_m = 1e-3;       ///< every pad within this of its contact.
  double max_surface_distance_m = 5e-4;  ///< every contact within this of the object surface.
  double max_penetration_m = 1e-3;       ///< no link deeper than this inside the object.
  /// With a table: no link hull vertex lower than z_table - max_table_penetration_m.
  double max_table_penetration_m = 1e-3;
  double joint_limit_tolerance = 1e-9;  ///< q within [q_lower - tol, q_upper + tol].
  bool table = false;                   ///< the object rests on the plane z = z_table.
  double z_table = 0;                   ///< table height (object frame) when `table`.
  /// False (for search loops): links and sample groups whose Lipschitz lower bound of the signed
  /// distance exceeds -max_penetration_m are not sampled, so the verdict and any penetration
  /// beyond the limit stay exact, but a reported max_penetration_m within the limit may be
  /// smaller than the true one. True: the exact value (what planners report).
  bool exact_penetration = true;
  /// True (for search loops): the checks stop at the first failing one, in the order of
  /// AcceptanceReport::reason (force closure, limits, reach, surface, self-collision, penetration,
  /// table), so the
  /// verdict and the reason are the same but the measures of the checks not run stay 0. The
  /// hand-object distances, the costly part, then run only for grasps that reach their contacts.
  bool stop_at_first_failure = false;
  /// Checks every field; on failure writes the field name into *error.
  bool IsValid(std::string* error) const;
};

/// Verdict of the acceptance check, with the measured values.
struct AcceptanceReport {
  bool accepted = false;
  bool force_closure = false;  ///< quality.J > 0.
  bool reach_ok = false;
  bool surface_ok = false;
  bool penetration_ok = false;
  bool self_collision_ok = false;  ///< no two links overlap by more than max_penetration_m.
  bool table_ok = false;
  bool limits_ok = false;
  double max_reach_error_m = 0;
  double max_surface_distance_m = 0;
  double max_penetration_m = 0;  ///< max(0, -min signed distance of any link to the object).
  /// max(0, -min signed distance between the hulls of two links the checker pairs: links of
  /// different fingers, and finger links against the palm).
  double max_self_penetration_m = 0;
  double min_table_clearance_m = 0;  ///< lowest hull vertex above the table (with a table).
  std::string reason;  ///< "" when accepted, else the first failed check with its value.
};

/// @brief The acceptance check of both planners: force closure (grasp.quality.J > 0), every
/// planned contact within max_reach_error_m of where its pad's link touches it (LinkTouchPoint at
/// the FK of grasp.q, grasp.X_OH: the pad point itself when the pad faces the surface), every
/// touching contact (AddTouchingContacts) within max_reach_error_m of its link's hull, every
/// contact within max_surface_distance_m of the surface (|signed distance|), no link penetrating
/// the object by more than max_penetration_m (kinematics::HandObjectDistances on the link hulls),
/// no two links overlapping by more than max_penetration_m (finger against finger and finger
/// against palm: `self`, FCL on the link hulls), with a table nothing below it, and q within the
/// joint limits. Does not modify the grasp.
/// @param self The hand's self-collision checker, built once per hand with include_palm = true
///   (MakeAcceptanceSelfChecker); immutable, so one serves every thread.
/// @param[in,out] scratch HandData for `hand` (FK of the grasp on return).
/// @throws std::invalid_argument if q has the wrong size or an option is bad.
AcceptanceReport CheckAcceptance(const meshes::ObjectModel& object,
                                 const kinematics::HandModel& hand,
                                 const kinematics::SelfCollisionChecker& self,
                                 const PlannedGrasp& grasp, const AcceptanceOptions& options,
                                 kinematics::HandData* scratch);

/// The self-collision checker acceptance uses for `hand`: finger-finger and finger-palm pairs
/// (pairs already touching in the reference pose, such as a knuckle seated in the palm, excluded).
/// `hand` must outlive it.
kinematics::SelfCollisionChecker MakeAcceptanceSelfChecker(const kinematics::HandModel& hand);

/// Objects below this many acceptance tolerances across cannot be told from a miss: with the
/// defaults (1 mm reach and penetration) anything under 5 mm, the loader's unit-check floor.
inline constexpr double kMinObjectSizeInTolerances = 5.0;

/// @brief Whether the object is too small for the acceptance check to mean anything: its
/// largest bounding-box extent is below kMinObjectSizeInTolerances × the larger of the reach and
/// penetration limits (a 1 mm ball "passes" every check with the fingertips anywhere on it).
/// Both planners then answer `unreachable` at once; *why (if given) says so with the sizes.
bool TooSmallForAcceptance(const meshes::ObjectModel& object, const AcceptanceOptions& options,
                           std::string* why);

/// @brief Gives every link that touches the object in the grasp's pose, besides the links already
/// holding a contact, its contact, so that J and epsilon describe the grasp physics sees (inner
/// links, the palm). A link touches when its signed distance to the object
/// (kinematics::HandObjectDistances: hull samples, and object vertices inside the hull) is at most
/// options.max_surface_distance_m; its contact is the object's surface point nearest the link's
/// closest sample (that distance's witness), with the inward surface normal there (minus the
/// signed-distance gradient), on the link's role pad (GraspContact::planned = false). Links
/// without a role pad (knuckles), and surface points without a normal (a zero gradient, only on
/// zero-area triangles), carry none. FK of grasp.q is left in *scratch.
void AddTouchingContacts(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                         const AcceptanceOptions& options, PlannedGrasp* grasp,
                         kinematics::HandData* scratch);

/// Copies the measured reach error, penetration and self-penetration of `report` into `grasp`.
void StoreAcceptanceMeasures(const AcceptanceReport& report, PlannedGrasp* grasp);

/// Contacts of a grasp as quality contacts (same order).
std::vector<quality::Contact> QualityContacts(const PlannedGrasp& grasp);

/// The reported quality: quality::EvaluateGraspQuality of the grasp's contacts with the object's
/// center and torque_scale, so it equals `trigrasp quality` on the same contacts and settings.
/// With `epsilon_facet`, also the wrench points spanning the facet nearest O (see
/// quality::EvaluateGraspQuality).
quality::GraspQuality ReportedQuality(const meshes::ObjectModel& object, const PlannedGrasp& grasp,
                                      const quality::QualityOptions& options,
                                      std::vector<int>* epsilon_facet = nullptr);

/// The wrench points ReportedQuality evaluates for these contacts (validated, in the object's
/// frame), and for a grasp's contacts.
/// @throws std::invalid_argument as ReportedQuality does for invalid contacts.
Eigen::Matrix<double, 6, Eigen::Dynamic> ReportedWrenchPoints(
    const meshes::ObjectModel& object, const std::vector<quality::Contact>& contacts,
    const quality::QualityOptions& options);
Eigen::Matrix<double, 6, Eigen::Dynamic> ReportedWrenchPoints(
    const meshes::ObjectModel& object, const PlannedGrasp& grasp,
    const quality::QualityOptions& options);

}  // namespace trigrasp::planning

#pragma once
/// @file
/// Grasp sets: the K best accepted grasps of a plan, kept diverse. Both planners hand every
/// accepted grasp to a GraspCollector; the plan reports its grasps best first.
///
/// Diversity rule: two grasps are *near* when they have the same grasp type, their wrist
/// positions are less than `min_position_m` apart and their wrist orientations less than
/// `min_angle_rad` apart (angle of the relative rotation). A grasp joins the set when it is near
/// none of the kept grasps (and the set has room, or it beats the worst kept one, which then
/// leaves); when it is near kept grasps it replaces them if it is better than all of them, and
/// is dropped otherwise. So kept grasps are never near each other, and a better grasp close to
/// a kept one takes its place. "Better" is a higher J_normalized (the same order as J); equal
/// values keep the earlier grasp.

#include <string>
#include <vector>

#include "kinematics/hand_data.h"
#include "meshes/object_model.h"
#include "planning/acceptance.h"
#include "planning/plan_result.h"
#include "quality/contact.h"

namespace trigrasp::planning {

/// The diversity rule of a grasp set.
struct DiversityOptions {
  double min_position_m = 0.01;                ///< 1 cm.
  double min_angle_rad = 0.26179938779914941;  ///< 15 degrees.
  /// Checks both fields (finite, >= 0); on failure writes "field: problem" into *error.
  bool IsValid(std::string* error) const;
};

/// @brief Whether `a` and `b` are near under `rule` (same type, position and angle both closer
/// than the rule's limits).
bool NearGrasps(const PlannedGrasp& a, const PlannedGrasp& b, const DiversityOptions& rule);

/// Keeps the `capacity` best mutually non-near grasps offered to it, best first.
class GraspCollector {
 public:
  /// @throws std::invalid_argument when capacity < 1 or the rule is invalid.
  GraspCollector(int capacity, const DiversityOptions& rule);

  /// What an offer did.
  enum class Outcome { kJoined, kReplaced, kDropped };

  /// Offers an accepted grasp (its quality.J_normalized ranks it).
  Outcome Offer(PlannedGrasp grasp);

  int capacity() const { return capacity_; }
  int size() const { return static_cast<int>(grasps_.size()); }
  bool full() const { return size() == capacity_; }
  /// Kept grasps, best first.
  const std::vector<PlannedGrasp>& grasps() const { return grasps_; }
  /// Lowest J_normalized kept (+inf when empty).
  double worst_J_normalized() const;
  /// Moves the kept grasps out (best first); the collector is empty afterwards.
  std::vector<PlannedGrasp> Take();

 private:
  int capacity_;
  DiversityOptions rule_;
  std::vector<PlannedGrasp> grasps_;  // sorted by J_normalized, descending; ties by arrival
};

/// @brief The reported form of collected grasps: each one gains the contacts of every other link
/// touching the object (AddTouchingContacts), its quality is the full evaluation of those final
/// contacts (ReportedQuality, with epsilon and volume) and its acceptance is checked again
/// with exact measures (stored in the grasp); grasps that fail it are dropped (the last reason
/// goes to *rejection when given). Sorted by the reported J, best first (stable).
/// @param[in] acceptance the request's tolerances (exact_penetration is set here).
/// @param[in] self the hand's acceptance self-collision checker (MakeAcceptanceSelfChecker).
/// @param[in,out] data HandData of `hand` (scratch).
std::vector<PlannedGrasp> FinalizeGrasps(std::vector<PlannedGrasp> grasps,
                                         const meshes::ObjectModel& object,
                                         const kinematics::HandModel& hand,
                                         const kinematics::SelfCollisionChecker& self,
                                         const quality::QualityOptions& quality,
                                         const AcceptanceOptions& acceptance,
                                         kinematics::HandData* data, std::string* rejection);

}  // namespace trigrasp::planning

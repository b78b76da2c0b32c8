#pragma once
/// @file
/// The sentences both planners put in PlanResult::message: about the object, the hand or the
/// request, never an identifier of the code.

#include <Eigen/Core>
#include <limits>
#include <string>

#include "kinematics/hand_model.h"
#include "planning/acceptance.h"
#include "taxonomy/grasp_type.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning::internal {

/// The grasp type in prose: "pinch", "thumb-supported pinch", "spherical", "palm-supported pinch".
std::string GraspTypeProse(taxonomy::GraspType type);

/// Why a preform gave no contacts: "a finger ray missed the object", "a finger ray started inside
/// the object".
std::string PreformFailureSentence(taxonomy::PreformStatus status);

/// A length in millimetres with three decimals: 0.0123 -> "12.300 mm".
std::string Mm(double metres);

/// "1 quality evaluation", "12 quality evaluations".
std::string QualityEvaluations(long n);

/// @brief The message of a success: "<type> grasp accepted (J = <J>) after <n> quality
/// evaluations", or for a set of `count` > 1 grasps "<count> grasps accepted (best: <type>,
/// J = <J>) after <n> quality evaluations" (type and J of the best).
std::string AcceptedMessage(taxonomy::GraspType type, double J, long evaluations, int count = 1);

/// @brief The message of status unreachable: force-closure contacts were found but no hand
/// configuration on them passed the acceptance check, with the last check that failed
/// (`last_failure`, an AcceptanceReport::reason; "" = none was realised).
std::string UnreachableMessage(const std::string& last_failure);

/// @brief Every check a realised grasp failed, with its measured value and limit, worst first
/// (by measured / limit): reach, surface distance, penetration, self-collision (two links
/// overlapping), table, joint limits (`q` is the
/// grasp's joints, checked against the hand's limits), e.g. "a pad is 20.842 mm from its contact
/// (limit 1.000 mm) and a link penetrates the object by 3.036 mm (limit 1.000 mm)". Force closure
/// is not among them (the planners realise force-closure contacts only). Measures the check did
/// not take (AcceptanceOptions::stop_at_first_failure) count as met.
/// @param[out] worst the largest measured / limit of a failed check (a joint's excess over the
/// limits is measured against joint_limit_tolerance); 0 when none failed.
std::string ViolationSentence(const AcceptanceReport& report, const AcceptanceOptions& options,
                              const kinematics::HandModel& hand, const Eigen::VectorXd& q,
                              double* worst);

/// The closest rejected grasp of a plan: the one whose worst violation (ViolationSentence) is
/// smallest; the first one offered wins ties.
class ClosestRejection {
 public:
  /// Offers a rejected grasp of `type` (`report` from CheckAcceptance with `options`).
  void Offer(taxonomy::GraspType type, const AcceptanceReport& report,
             const AcceptanceOptions& options, const kinematics::HandModel& hand,
             const Eigen::VectorXd& q);
  bool empty() const { return sentence_.empty(); }
  taxonomy::GraspType type() const { return type_; }
  /// Its worst violation, measured / limit.
  double worst() const { return worst_; }
  /// Its failed checks (ViolationSentence).
  const std::string& violations() const { return sentence_; }

 private:
  taxonomy::GraspType type_ = taxonomy::GraspType::kPinch;
  double worst_ = std::numeric_limits<double>::infinity();
  std::string sentence_;
};

/// @brief The message of status unreachable with the closest rejected grasp: "force-closure
/// contacts were found, but no placement of the hand on them passed the acceptance check; the
/// closest was a <type> grasp, where <violations>". Without one: UnreachableMessage("").
std::string UnreachableMessage(const ClosestRejection& closest);

/// The message of status no_force_closure: `any_contacts` false = no preform put every finger on
/// the object (`last_ray_failure` says why), else none of the contact sets was force closure.
std::string NoForceClosureMessage(bool any_contacts, const std::string& last_ray_failure);

}  // namespace trigrasp::planning::internal

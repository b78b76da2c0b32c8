#pragma once
/// @file
/// The sentences both planners put in PlanResult::message: about the object, the hand or the
/// request, never an identifier of the code.

#include <string>

#include "taxonomy/grasp_type.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning::internal {

/// The grasp type in prose: "pinch", "thumb-supported pinch", "spherical", "palm-supported pinch".
std::string GraspTypeProse(taxonomy::GraspType type);

/// Why a preform gave no contacts: "a finger ray missed the object", "a finger ray started inside
/// the object".
std::string PreformFailureSentence(taxonomy::PreformStatus status);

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

/// The message of status no_force_closure: `any_contacts` false = no preform put every finger on
/// the object (`last_ray_failure` says why), else none of the contact sets was force closure.
std::string NoForceClosureMessage(bool any_contacts, const std::string& last_ray_failure);

}  // namespace trigrasp::planning::internal

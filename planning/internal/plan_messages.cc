#include "planning/internal/plan_messages.h"

#include <cstdio>

namespace trigrasp::planning::internal {

std::string GraspTypeProse(taxonomy::GraspType type) {
  switch (type) {
    case taxonomy::GraspType::kPinch:
      return "pinch";
    case taxonomy::GraspType::kThumbSupportedPinch:
      return "thumb-supported pinch";
    case taxonomy::GraspType::kSpherical:
      return "spherical";
    case taxonomy::GraspType::kPalmSupportedPinch:
      return "palm-supported pinch";
  }
  return "unknown";
}

std::string PreformFailureSentence(taxonomy::PreformStatus status) {
  switch (status) {
    case taxonomy::PreformStatus::kOk:
      return "every finger ray hit the object";
    case taxonomy::PreformStatus::kRayMissed:
      return "a finger ray missed the object";
    case taxonomy::PreformStatus::kBackFacing:
      return "a finger ray started inside the object";
  }
  return "a finger ray failed";
}

std::string QualityEvaluations(long n) {
  return std::to_string(n) + (n == 1 ? " quality evaluation" : " quality evaluations");
}

std::string AcceptedMessage(taxonomy::GraspType type, double J, long evaluations, int count) {
  char j[64];
  std::snprintf(j, sizeof(j), "%.4g", J);
  const std::string after = ") after " + QualityEvaluations(evaluations);
  if (count > 1) {
    return std::to_string(count) + " grasps accepted (best: " + GraspTypeProse(type) +
           ", J = " + j + after;
  }
  return GraspTypeProse(type) + " grasp accepted (J = " + j + after;
}

std::string UnreachableMessage(const std::string& last_failure) {
  std::string m =
      "force-closure contacts were found, but no placement of the hand on them passed the "
      "acceptance check";
  if (!last_failure.empty()) m += " (last attempt: " + last_failure + ")";
  return m;
}

std::string NoForceClosureMessage(bool any_contacts, const std::string& last_ray_failure) {
  if (any_contacts) return "none of the contact sets found on the object is force closure";
  return "no preform put every finger on the object (" +
         (last_ray_failure.empty() ? std::string("none was tried") : last_ray_failure) + ")";
}

}  // namespace trigrasp::planning::internal

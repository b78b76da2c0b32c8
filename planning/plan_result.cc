#include "planning/plan_result.h"

namespace trigrasp::planning {

std::string_view PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kNoForceClosure:
      return "no_force_closure";
    case PlanStatus::kUnreachable:
      return "unreachable";
    case PlanStatus::kTimeLimit:
      return "time_limit";
  }
  return "unknown";
}

}  // namespace trigrasp::planning

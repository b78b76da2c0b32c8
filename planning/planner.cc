#include "planning/planner.h"

#include <stdexcept>
#include <string>

namespace trigrasp::planning {

std::string_view PlannerKindName(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::kOptimize:
      return "optimize";
    case PlannerKind::kRandom:
      return "random";
  }
  return "unknown";
}

std::optional<PlannerKind> ParsePlannerKind(std::string_view name) {
  for (PlannerKind kind : {PlannerKind::kOptimize, PlannerKind::kRandom}) {
    if (PlannerKindName(kind) == name) return kind;
  }
  return std::nullopt;
}

PlannerKind PlannerKindFromName(std::string_view name) {
  const std::optional<PlannerKind> kind = ParsePlannerKind(name);
  if (!kind) {
    throw std::invalid_argument("planner: unknown planner '" + std::string(name) +
                                "' (optimize, random)");
  }
  return *kind;
}

PlanResult Plan(const PlanRequest& request, const PlannerOptions& options) {
  switch (options.planner) {
    case PlannerKind::kRandom:
      return PlanRandom(request, options.random);
    case PlannerKind::kOptimize:
      return PlanOptimize(request, options.optimize).plan;
  }
  throw std::invalid_argument("planner: not a PlannerKind");
}

}  // namespace trigrasp::planning

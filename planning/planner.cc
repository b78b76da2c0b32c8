#include "planning/planner.h"

#include <algorithm>
#include <cstdio>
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

namespace {

PlanResult Dispatch(const PlanRequest& request, const PlannerOptions& options) {
  switch (options.planner) {
    case PlannerKind::kRandom:
      return PlanRandom(request, options.random);
    case PlannerKind::kOptimize:
      return PlanOptimize(request, options.optimize).plan;
  }
  throw std::invalid_argument("planner: not a PlannerKind");
}

std::string Ms(double ms) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.0f ms", ms);
  return buf;
}

}  // namespace

PlanResult Plan(const PlanRequest& request, const PlannerOptions& options) {
  const Budget& budget = request.budget;
  std::string error;
  if (!budget.IsValid(&error)) throw std::invalid_argument(error);
  PlanResult result;
  if (budget.time_limit_ms > 0 && budget.spent_ms > 0) {
    // The planner gets what is left (at least 1 us: it still validates and answers time_limit).
    PlanRequest rest = request;
    rest.budget.time_limit_ms = std::max(budget.time_limit_ms - budget.spent_ms, 1e-3);
    rest.budget.spent_ms = 0;
    result = Dispatch(rest, options);
  } else {
    result = Dispatch(request, options);
  }
  if (result.status == PlanStatus::kTimeLimit) {
    result.message =
        "the time limit of " + Ms(budget.time_limit_ms) + " ran out before any grasp was accepted";
    if (budget.spent_ms > 0) {
      result.message += " (loading and fitting took " + Ms(budget.spent_ms) + " of it)";
    }
  }
  return result;
}

}  // namespace trigrasp::planning

#pragma once
/// @file
/// The front door of planning: Plan(request, planner options) runs the chosen planner on a
/// validated request and returns its PlanResult. The command line, the Python module, the
/// benchmarks and the tests all plan through it (or through the planner it dispatches to).

#include <optional>
#include <string_view>

#include "planning/optimizer.h"
#include "planning/plan_request.h"
#include "planning/plan_result.h"
#include "planning/random_planner.h"

namespace trigrasp::planning {

/// The planners (contract §7 `planner`).
enum class PlannerKind {
  kOptimize,  ///< Continuous optimisation (PlanOptimize), the default.
  kRandom,    ///< The paper's random re-sampling (PlanRandom), the baseline.
};

/// "optimize", "random".
std::string_view PlannerKindName(PlannerKind kind);

/// Inverse of PlannerKindName (exact match); std::nullopt for an unknown name.
std::optional<PlannerKind> ParsePlannerKind(std::string_view name);

/// @brief ParsePlannerKind, or else std::invalid_argument "planner: unknown planner 'NAME'
/// (optimize, random)".
PlannerKind PlannerKindFromName(std::string_view name);

/// Which planner, with the knobs of each (only the chosen one's are used and checked).
struct PlannerOptions {
  PlannerKind planner = PlannerKind::kOptimize;
  RandomPlannerOptions random;
  OptimizerOptions optimize;
};

/// @brief Plans `request` with `options.planner`: PlanRandom(request, options.random) or
/// PlanOptimize(request, options.optimize).plan, given what remains of the time limit after
/// request.budget.spent_ms. A time-limited result says how long the limit was and how much of it
/// loading and fitting took.
/// @throws std::invalid_argument naming the field when the request (PlanRequest::IsValid) or the
///   chosen planner's options are invalid.
PlanResult Plan(const PlanRequest& request, const PlannerOptions& options = {});

}  // namespace trigrasp::planning

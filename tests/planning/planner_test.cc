// The front door: Plan(request, options) is the chosen planner on the same request, bit for bit,
// and the planner names round-trip.

#include "planning/planner.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "meshes/object_model.h"
#include "tests/planning/planning_test_util.h"

namespace trigrasp::planning {
namespace {

using testing::ExpectSamePlan;

TEST(PlannerTest, PlanIsTheChosenPlanner) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  PlanRequest request = MakePlanRequest(object, testing::Barrett8());
  request.budget.max_evaluations = 300;  // the budget, not the clock, ends both searches
  request.seed = 4;
  PlannerOptions options;
  options.planner = PlannerKind::kRandom;
  options.random.trials_per_type = 7;
  const PlanResult random = Plan(request, options);
  ExpectSamePlan(random, PlanRandom(request, options.random));
  options.planner = PlannerKind::kOptimize;
  options.optimize.nlopt_evaluations = 10;
  const PlanResult optimized = Plan(request, options);
  ExpectSamePlan(optimized, PlanOptimize(request, options.optimize).plan);
  // Both did real work and found a grasp of the cylinder within the budget.
  EXPECT_EQ(random.status, PlanStatus::kSuccess) << random.message;
  EXPECT_EQ(optimized.status, PlanStatus::kSuccess) << optimized.message;
  EXPECT_LE(random.stats.quality_evaluations, 300);
  EXPECT_LE(optimized.stats.quality_evaluations, 300);
}

TEST(PlannerTest, OnlyTheChosenPlannersOptionsAreChecked) {
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.04");
  PlanRequest request = MakePlanRequest(object, testing::Barrett8());
  request.budget.max_evaluations = 30;
  PlannerOptions options;
  options.planner = PlannerKind::kOptimize;
  options.random.trials_per_type = 0;  // not the chosen planner's: ignored
  EXPECT_NO_THROW(Plan(request, options));
  options.planner = PlannerKind::kRandom;
  EXPECT_THROW(Plan(request, options), std::invalid_argument);
}

TEST(PlannerTest, NamesRoundTrip) {
  for (PlannerKind kind : {PlannerKind::kOptimize, PlannerKind::kRandom}) {
    EXPECT_EQ(ParsePlannerKind(PlannerKindName(kind)), kind);
    EXPECT_EQ(PlannerKindFromName(PlannerKindName(kind)), kind);
  }
  EXPECT_EQ(PlannerKindName(PlannerKind::kOptimize), "optimize");
  EXPECT_EQ(PlannerKindName(PlannerKind::kRandom), "random");
  EXPECT_FALSE(ParsePlannerKind("Random").has_value());
  try {
    PlannerKindFromName("magic");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "planner: unknown planner 'magic' (optimize, random)");
  }
}

}  // namespace
}  // namespace trigrasp::planning

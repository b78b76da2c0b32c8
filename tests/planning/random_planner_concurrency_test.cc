// Thread safety of the random planner: one immutable ObjectModel and HandModel shared by
// two threads that plan at the same time must give each thread exactly the answer of a
// single-threaded run (same seed; the evaluation budget, not the clock, ends the search, so the
// planner is deterministic). Run under ThreadSanitizer by scripts/tsan (CTest tests named
// *Concurrency*); in the normal build it checks the results only.

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/plan_request.h"
#include "planning/random_planner.h"
#include "tests/planning/planning_test_util.h"

namespace trigrasp::planning {
namespace {

// One fit per object, shared by every request (as a caller planning it many times would).
PlanRequest Request(const PlanRequest& base, std::uint64_t seed) {
  PlanRequest request = base;
  request.seed = seed;
  request.budget.max_evaluations = 120;  // small: TSan slows the planner ~10x; it ends every run
  request.budget.time_limit_ms = 0;      // no clock: deterministic per seed
  return request;
}

RandomPlannerOptions Options() {
  RandomPlannerOptions o;
  o.max_rounds = 3;
  return o;
}

TEST(RandomPlannerConcurrency, TwoThreadsSharingModelsGiveTheSingleThreadedAnswers) {
  // A mesh object (Embree rays, mesh signed distance) and a primitive object (exact queries).
  const std::vector<meshes::ObjectModel> objects = {
      meshes::LoadObject("cylinder:0.03,0.12"),
      meshes::ObjectModel::FromMesh(
          meshes::Tessellate(meshes::ParsePrimitiveSpec("box:0.06,0.05,0.1"), 16), "box mesh")};
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  for (const auto& object : objects) {
    SCOPED_TRACE(object.source());
    const PlanRequest base = MakePlanRequest(object, hand);
    // Reference answers, one thread.
    const PlanResult ref1 = PlanRandom(Request(base, 1), Options());
    const PlanResult ref2 = PlanRandom(Request(base, 2), Options());
    // Both cores at once, each thread with its own seed, sharing object and hand.
    PlanResult got1, got2;
    std::thread t1([&] { got1 = PlanRandom(Request(base, 1), Options()); });
    std::thread t2([&] { got2 = PlanRandom(Request(base, 2), Options()); });
    t1.join();
    t2.join();
    testing::ExpectSamePlan(ref1, got1);
    testing::ExpectSamePlan(ref2, got2);
    // The runs did work (a plan that evaluates nothing would trivially agree).
    EXPECT_GT(ref1.stats.quality_evaluations, 0);
  }
}

}  // namespace
}  // namespace trigrasp::planning

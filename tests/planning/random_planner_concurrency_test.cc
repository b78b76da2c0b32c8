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

// Bitwise equality: the same computation on the same inputs, only on another thread.
void ExpectSame(const PlanResult& a, const PlanResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.stats.quality_evaluations, b.stats.quality_evaluations);
  EXPECT_EQ(a.stats.solver_iterations, b.stats.solver_iterations);
  EXPECT_EQ(a.stats.seeds_tried, b.stats.seeds_tried);
  ASSERT_EQ(a.grasp.has_value(), b.grasp.has_value());
  if (!a.grasp) return;
  EXPECT_EQ(a.grasp->type, b.grasp->type);
  EXPECT_EQ(a.grasp->preform, b.grasp->preform);
  EXPECT_TRUE(a.grasp->X_OH.matrix() == b.grasp->X_OH.matrix());
  EXPECT_TRUE(a.grasp->q == b.grasp->q);
  EXPECT_EQ(a.grasp->quality.J_normalized, b.grasp->quality.J_normalized);
  ASSERT_EQ(a.grasp->contacts.size(), b.grasp->contacts.size());
  for (size_t i = 0; i < a.grasp->contacts.size(); ++i) {
    EXPECT_TRUE(a.grasp->contacts[i].p_OC == b.grasp->contacts[i].p_OC);
    EXPECT_TRUE(a.grasp->contacts[i].nhat_OC == b.grasp->contacts[i].nhat_OC);
  }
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
    ExpectSame(ref1, got1);
    ExpectSame(ref2, got2);
    // The runs did work (a plan that evaluates nothing would trivially agree).
    EXPECT_GT(ref1.stats.quality_evaluations, 0);
  }
}

}  // namespace
}  // namespace trigrasp::planning

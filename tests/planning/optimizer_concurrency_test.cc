// Thread safety of the optimising planner: one immutable ObjectModel and HandModel shared by two
// threads that plan at the same time must give each thread exactly the answer of a
// single-threaded run with the same seed (the evaluation budget ends the search, the time limit
// is far away, so the optimiser is deterministic per seed; Ipopt solves are serialised inside the
// backend, which must not change any answer). Run under ThreadSanitizer by scripts/tsan (CTest
// tests named *Concurrency*); in the normal build it checks the results only.

#include <gtest/gtest.h>

#include <thread>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/optimizer.h"
#include "planning/plan_request.h"

namespace trigrasp::planning {
namespace {

PlanRequest Request(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                    std::uint64_t seed) {
  PlanRequest request = MakePlanRequest(object, hand);
  request.seed = seed;
  request.budget.time_limit_ms = 600000;  // never binds: the evaluation budget ends the search
  request.budget.max_evaluations = 400;   // small: TSan slows everything ~10x
  return request;
}

OptimizerOptions Options() {
  OptimizerOptions o;
  o.nlopt_evaluations = 20;
  o.ipopt_max_iterations = 10;
  return o;
}

// Bitwise equality: the same computation on the same inputs, only on another thread.
void ExpectSame(const OptimizerResult& a, const OptimizerResult& b) {
  EXPECT_EQ(a.plan.status, b.plan.status);
  EXPECT_EQ(a.plan.message, b.plan.message);
  EXPECT_EQ(a.summary.quality_evaluations, b.summary.quality_evaluations);
  EXPECT_EQ(a.summary.ipopt_iterations, b.summary.ipopt_iterations);
  EXPECT_EQ(a.summary.nlopt_evaluations, b.summary.nlopt_evaluations);
  EXPECT_EQ(a.summary.samples, b.summary.samples);
  EXPECT_EQ(a.summary.realizations, b.summary.realizations);
  ASSERT_EQ(a.polishes.size(), b.polishes.size());
  for (size_t i = 0; i < a.polishes.size(); ++i) {
    EXPECT_EQ(a.polishes[i].start_J_normalized, b.polishes[i].start_J_normalized);
    EXPECT_EQ(a.polishes[i].result_J_normalized, b.polishes[i].result_J_normalized);
    EXPECT_EQ(a.polishes[i].iterations, b.polishes[i].iterations);
  }
  ASSERT_EQ(a.plan.grasp.has_value(), b.plan.grasp.has_value());
  if (!a.plan.grasp) return;
  EXPECT_EQ(a.plan.grasp->type, b.plan.grasp->type);
  EXPECT_EQ(a.plan.grasp->preform, b.plan.grasp->preform);
  EXPECT_TRUE(a.plan.grasp->X_OH.matrix() == b.plan.grasp->X_OH.matrix());
  EXPECT_TRUE(a.plan.grasp->q == b.plan.grasp->q);
  EXPECT_EQ(a.plan.grasp->quality.J_normalized, b.plan.grasp->quality.J_normalized);
}

TEST(OptimizerConcurrency, TwoThreadsSharingModelsGiveTheSingleThreadedAnswers) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  const OptimizerResult ref1 = PlanOptimize(Request(object, hand, 1), Options());
  const OptimizerResult ref2 = PlanOptimize(Request(object, hand, 2), Options());
  OptimizerResult got1, got2;
  std::thread t1([&] { got1 = PlanOptimize(Request(object, hand, 1), Options()); });
  std::thread t2([&] { got2 = PlanOptimize(Request(object, hand, 2), Options()); });
  t1.join();
  t2.join();
  ExpectSame(ref1, got1);
  ExpectSame(ref2, got2);
  // The runs did work (a search that evaluates nothing would trivially agree).
  EXPECT_GT(ref1.summary.quality_evaluations, 0);
  EXPECT_GT(ref1.summary.chains, 0);
}

}  // namespace
}  // namespace trigrasp::planning

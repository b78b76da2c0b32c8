// Grasp sets through the front door: with num_grasps = K both planners return at most K grasps,
// best first, pairwise diverse, each one accepted by an exact re-check and reporting the quality
// that quality::EvaluateGraspQuality gives its contacts; grasp = grasps[0]. The random planner's
// set extends the single-grasp search (the same random stream), so its best is at least as good
// as the K = 1 grasp; the optimiser's search is unchanged, so its best is the K = 1 grasp.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "kinematics/hand_data.h"
#include "meshes/object_model.h"
#include "planning/acceptance.h"
#include "planning/grasp_set.h"
#include "planning/plan_request.h"
#include "planning/planner.h"
#include "quality/grasp_quality.h"
#include "tests/planning/planning_test_util.h"

namespace trigrasp::planning {
namespace {

using testing::Barrett8;

bool SameGrasp(const PlannedGrasp& a, const PlannedGrasp& b) {
  return a.type == b.type && a.preform == b.preform && a.X_OH.matrix() == b.X_OH.matrix() &&
         a.q == b.q && a.quality.J == b.quality.J && a.quality.epsilon == b.quality.epsilon &&
         a.max_penetration_m == b.max_penetration_m;
}

// The set's own invariants, and each grasp re-checked independently of the planner's loop.
void ExpectValidSet(const PlanRequest& request, const PlanResult& r, int k) {
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
  ASSERT_FALSE(r.grasps.empty());
  ASSERT_LE(static_cast<int>(r.grasps.size()), k);
  ASSERT_TRUE(r.grasp.has_value());
  EXPECT_TRUE(SameGrasp(*r.grasp, r.grasps.front()));
  kinematics::HandData data(*request.hand);
  const kinematics::SelfCollisionChecker self = MakeAcceptanceSelfChecker(*request.hand);
  AcceptanceOptions exact = request.acceptance;
  exact.exact_penetration = true;
  quality::WrenchFrame frame;
  frame.center = request.object->center();
  frame.torque_scale = request.object->torque_scale();
  for (size_t i = 0; i < r.grasps.size(); ++i) {
    const PlannedGrasp& g = r.grasps[i];
    if (i > 0) {
      // Best first; J within 1e-6 (relative) is a tie, which the optimiser breaks by ε.
      EXPECT_GE(r.grasps[i - 1].quality.J, g.quality.J * (1 - 1e-6)) << i;
    }
    for (size_t j = 0; j < i; ++j) {
      EXPECT_FALSE(NearGrasps(r.grasps[j], g, request.diversity)) << j << " and " << i;
    }
    const AcceptanceReport rep =
        CheckAcceptance(*request.object, *request.hand, self, g, exact, &data);
    EXPECT_TRUE(rep.accepted) << i << ": " << rep.reason;
    EXPECT_EQ(rep.max_penetration_m, g.max_penetration_m) << i;
    EXPECT_EQ(rep.max_self_penetration_m, g.max_self_penetration_m) << i;
    EXPECT_LE(g.max_self_penetration_m, exact.max_penetration_m) << i;
    const quality::GraspQuality q =
        quality::EvaluateGraspQuality(QualityContacts(g), request.quality, frame);
    EXPECT_EQ(q.J, g.quality.J) << i;
    EXPECT_EQ(q.epsilon, g.quality.epsilon) << i;
    EXPECT_EQ(q.volume, g.quality.volume) << i;
  }
}

TEST(GraspSetPlan, RandomPlannerSetExtendsTheSingleGrasp) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  PlanRequest request = MakePlanRequest(object, Barrett8());
  PlannerOptions options;
  options.planner = PlannerKind::kRandom;
  const PlanResult one = Plan(request, options);
  ASSERT_EQ(one.grasps.size(), 1u);
  ExpectValidSet(request, one, 1);

  request.num_grasps = 8;
  const PlanResult set = Plan(request, options);
  ExpectValidSet(request, set, 8);
  EXPECT_EQ(set.grasps.size(), 8u) << set.message;  // a cylinder has many diverse grasps
  EXPECT_GE(set.grasps.front().quality.J, one.grasp->quality.J);
  EXPECT_GT(set.stats.quality_evaluations, one.stats.quality_evaluations);
  // Several grasp types take part (the cylinder allows all four).
  std::vector<taxonomy::GraspType> types;
  for (const PlannedGrasp& g : set.grasps) {
    if (std::find(types.begin(), types.end(), g.type) == types.end()) types.push_back(g.type);
  }
  EXPECT_GE(types.size(), 2u);
  // Same seed, same set.
  const PlanResult again = Plan(request, options);
  ASSERT_EQ(again.grasps.size(), set.grasps.size());
  for (size_t i = 0; i < set.grasps.size(); ++i) {
    EXPECT_TRUE(SameGrasp(again.grasps[i], set.grasps[i])) << i;
  }
}

TEST(GraspSetPlan, OptimizerSetKeepsItsBestGrasp) {
  const meshes::ObjectModel object = meshes::LoadObject("box:0.06,0.05,0.12");
  PlanRequest request = MakePlanRequest(object, Barrett8());
  const PlanResult one = Plan(request, PlannerOptions{});
  request.num_grasps = 4;
  const PlanResult set = Plan(request, PlannerOptions{});
  ExpectValidSet(request, set, 4);
  ASSERT_TRUE(one.grasp.has_value());
  EXPECT_TRUE(SameGrasp(set.grasps.front(), *one.grasp));
}

TEST(GraspSetPlan, BadNumGraspsIsRefused) {
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.04");
  PlanRequest request = MakePlanRequest(object, Barrett8());
  request.num_grasps = 0;
  std::string error;
  EXPECT_FALSE(request.IsValid(&error));
  EXPECT_EQ(error, "num_grasps: 0 is less than 1");
  request.num_grasps = 2;
  request.diversity.min_position_m = -1;
  EXPECT_FALSE(request.IsValid(&error));
  EXPECT_EQ(error, "diversity.min_position_m: must be finite and >= 0");
}

}  // namespace
}  // namespace trigrasp::planning

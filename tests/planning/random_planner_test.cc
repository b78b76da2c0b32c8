// The random re-sampling planner: accepted grasps on the four primitives and the bundled cup and
// flask (each re-checked here independently of the planner's own acceptance code), determinism
// per seed, option validation, and the failure statuses.

#include "planning/random_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_collision.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/acceptance.h"
#include "quality/grasp_quality.h"
#include "tests/planning/planning_test_util.h"

namespace trigrasp::planning {
namespace {

// Hull facet samples are spread about this far apart (kinematics: default sample_spacing), so the
// nearest sample to a touching point is within about this distance of it.
constexpr double kSampleSpacing = 0.006;

class RandomPlannerTest : public ::testing::Test {
 protected:
  const kinematics::HandModel* hand_ = &testing::Barrett8();
};

// Independent re-check of an accepted grasp: each planned contact's link reaches the contact plane
// but not past it (its deepest hull vertex along the contact normal within 1 mm of the plane),
// each contact's link passes through the contact (a hull vertex, facet sample or the pad within
// 1 mm + the sample spacing of it), contacts on the surface within 0.5 mm, no link deeper than
// 1 mm, joints within limits, and the reported quality equal to a fresh EvaluateGraspQuality with
// the object's center and torque_scale.
void ExpectAccepted(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                    const PlannedGrasp& g, const quality::QualityOptions& qo) {
  kinematics::HandData data(hand);
  kinematics::ForwardKinematics(hand, g.q, &data, kinematics::FkLevel::kPoses);
  ASSERT_GE(g.contacts.size(), 3u);
  for (const GraspContact& c : g.contacts) {
    const kinematics::Pad& pad = hand.pad(c.pad);
    const Eigen::Isometry3d X_OL = g.X_OH * data.X_HL[pad.link];
    const kinematics::LinkHull& hull = hand.link(pad.link).hull;
    double deepest = -1e9, nearest = (X_OL * pad.p_LP - c.p_OC).norm();
    for (int i = 0; i < hull.vertices.cols(); ++i) {
      deepest = std::max(deepest, c.nhat_OC.dot(X_OL * hull.vertices.col(i) - c.p_OC));
      nearest = std::min(nearest, (X_OL * hull.vertices.col(i) - c.p_OC).norm());
    }
    for (int i = 0; i < hull.samples.cols(); ++i) {
      nearest = std::min(nearest, (X_OL * hull.samples.col(i) - c.p_OC).norm());
    }
    // A planned contact's link meets the contact plane; a link that touches elsewhere (an inner
    // link resting on a curved surface) may reach past that local plane.
    if (c.planned) {
      EXPECT_LE(std::abs(deepest), 1e-3) << c.finger;
    }
    EXPECT_LE(nearest, 1e-3 + kSampleSpacing) << c.finger;
    EXPECT_LE(std::abs(object.SignedDistance(c.p_OC).distance), 5e-4) << c.finger;
    EXPECT_NEAR(c.nhat_OC.norm(), 1.0, 1e-9);
    EXPECT_EQ(c.link, hand.pad(c.pad).link_name);
  }
  std::vector<kinematics::LinkDistance> d;
  kinematics::HandObjectDistances(hand, data, g.X_OH, object, {}, &d);
  for (const kinematics::LinkDistance& ld : d) EXPECT_GE(ld.distance, -1e-3) << ld.link;
  EXPECT_TRUE(hand.WithinLimits(g.q, 1e-9));
  EXPECT_LE(g.max_penetration_m, 1e-3);
  EXPECT_LE(g.max_reach_error_m, 1e-3);
  // No two fingers (or a finger and the palm) overlapping beyond the penetration limit.
  EXPECT_LE(testing::DeepestSelfOverlap(hand, g.q), 1e-3);
  EXPECT_LE(g.max_self_penetration_m, 1e-3);
  testing::ExpectEveryTouchingLinkHoldsAContact(object, hand, g, 5e-4);
  std::vector<quality::Contact> contacts;
  for (const GraspContact& c : g.contacts) contacts.push_back({c.p_OC, c.nhat_OC});
  quality::WrenchFrame frame;
  frame.center = object.center();
  frame.torque_scale = object.torque_scale();
  const quality::GraspQuality q = quality::EvaluateGraspQuality(contacts, qo, frame);
  EXPECT_TRUE(q.force_closure);
  EXPECT_GT(q.J, 0.0);
  EXPECT_EQ(q.J, g.quality.J);
  EXPECT_EQ(q.J_normalized, g.quality.J_normalized);
  EXPECT_EQ(q.epsilon, g.quality.epsilon);
}

TEST_F(RandomPlannerTest, SucceedsOnPrimitivesCupAndFlask) {
  for (const std::string spec : {"box:0.06,0.04,0.2", "sphere:0.035", "cylinder:0.03,0.12",
                                 "cone:0.04,0.01,0.15", "cup", "flask"}) {
    SCOPED_TRACE(spec);
    const meshes::ObjectModel object = meshes::LoadObject(spec);
    PlanRequest request = MakePlanRequest(object, *hand_);
    request.seed = 1;
    const PlanResult r = PlanRandom(request);
    ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
    ASSERT_TRUE(r.grasp.has_value());
    ExpectAccepted(object, *hand_, *r.grasp, request.quality);
    EXPECT_GT(r.stats.quality_evaluations, 0);
    EXPECT_GE(r.stats.seeds_tried, 1);
    EXPECT_GT(r.stats.time_ms, 0.0);
  }
}

TEST_F(RandomPlannerTest, SameSeedSameResultDifferentSeedDiffers) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  PlanRequest request = MakePlanRequest(object, *hand_);
  request.seed = 7;
  const PlanResult a = PlanRandom(request);
  const PlanResult b = PlanRandom(request);
  ASSERT_TRUE(a.grasp && b.grasp);
  EXPECT_EQ(a.stats.quality_evaluations, b.stats.quality_evaluations);
  EXPECT_EQ(a.grasp->preform, b.grasp->preform);
  EXPECT_EQ(a.grasp->q, b.grasp->q);
  EXPECT_EQ(a.grasp->X_OH.matrix(), b.grasp->X_OH.matrix());
  request.seed = 8;
  const PlanResult c = PlanRandom(request);
  ASSERT_TRUE(c.grasp);
  EXPECT_NE(a.grasp->preform, c.grasp->preform);
}

TEST_F(RandomPlannerTest, RequestedTypeOnly) {
  const meshes::ObjectModel object = meshes::LoadObject("box:0.06,0.04,0.2");
  PlanRequest request =
      MakePlanRequest(object, *hand_, {taxonomy::GraspType::kThumbSupportedPinch});
  const PlanResult r = PlanRandom(request);
  if (r.grasp) {
    EXPECT_EQ(r.grasp->type, taxonomy::GraspType::kThumbSupportedPinch);
  }
  // Not in Table 2 for a box: refused by the factory and, in a request built by hand, by the
  // planner.
  EXPECT_THROW(MakePlanRequest(object, *hand_, {taxonomy::GraspType::kSpherical}),
               std::invalid_argument);
  request.grasp_types = {taxonomy::GraspType::kSpherical};
  EXPECT_THROW(PlanRandom(request), std::invalid_argument);
}

// Three or four frictionless contacts can never be force closure (rank <= 4 < 6), so the
// planner exhausts its budget with no_force_closure, after exactly max_evaluations evaluations.
TEST_F(RandomPlannerTest, FrictionlessGivesNoForceClosure) {
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.035");
  PlanRequest request = MakePlanRequest(object, *hand_);
  request.quality.model = quality::ContactModel::kFrictionless;
  request.budget.max_evaluations = 50;
  const PlanResult r = PlanRandom(request);
  EXPECT_EQ(r.status, PlanStatus::kNoForceClosure);
  EXPECT_FALSE(r.grasp.has_value());
  EXPECT_EQ(r.stats.quality_evaluations, 50);
  EXPECT_FALSE(r.message.empty());
}

TEST_F(RandomPlannerTest, BadOptionsThrowNamingTheField) {
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.035");
  const PlanRequest good = MakePlanRequest(object, *hand_);
  auto expect_throw = [&](const PlanRequest& request, const RandomPlannerOptions& o,
                          const std::string& message) {
    try {
      PlanRandom(request, o);
      ADD_FAILURE() << "no throw for " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u) << e.what();
    }
  };
  RandomPlannerOptions o;
  o.trials_per_type = 0;
  expect_throw(good, o, "random planner: trials_per_type");
  o = {};
  o.perturbation = 0;
  expect_throw(good, o, "random planner: perturbation");
  // The request's fields are checked by PlanRequest::IsValid, named as they are.
  PlanRequest request = good;
  request.quality.friction = -1;
  expect_throw(request, {}, "friction: ");
  request = good;
  request.budget.time_limit_ms = -5;
  expect_throw(request, {}, "time_limit_ms: ");
  request = good;
  request.budget.max_evaluations = -1;
  expect_throw(request, {}, "max_evaluations: ");
  request = good;
  request.acceptance.max_reach_error_m = -1;
  expect_throw(request, {}, "acceptance.max_reach_error_m");
  request = good;
  request.hand = nullptr;
  expect_throw(request, {}, "hand: missing");
}

// An object within a few acceptance tolerances across is unreachable at once
// (TooSmallForAcceptance), without a single quality evaluation.
TEST_F(RandomPlannerTest, ObjectWithinTheTolerancesIsUnreachable) {
  const meshes::ObjectModel tiny = meshes::LoadObject("sphere:0.0005");
  const PlanResult r = PlanRandom(MakePlanRequest(tiny, *hand_));
  EXPECT_EQ(r.status, PlanStatus::kUnreachable);
  EXPECT_FALSE(r.grasp.has_value());
  EXPECT_EQ(r.stats.quality_evaluations, 0);
}

// With a table under the object, an accepted grasp keeps every link above it.
TEST_F(RandomPlannerTest, TableKeepsHandAbove) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  PlanRequest request = MakePlanRequest(object, *hand_);
  request.acceptance.table = true;
  EXPECT_EQ(request.acceptance.z_table, object.bounds().min().z());  // the factory's table
  const PlanResult r = PlanRandom(request);
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
  kinematics::HandData data(*hand_);
  kinematics::ForwardKinematics(*hand_, r.grasp->q, &data, kinematics::FkLevel::kPoses);
  std::vector<kinematics::LinkDistance> d;
  kinematics::HandTableDistances(*hand_, data, r.grasp->X_OH, request.acceptance.z_table, &d);
  for (const kinematics::LinkDistance& ld : d) EXPECT_GE(ld.distance, -1e-3);
}

}  // namespace
}  // namespace trigrasp::planning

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

namespace trigrasp::planning {
namespace {

// Hull facet samples are spread about this far apart (kinematics: default sample_spacing), so the
// nearest sample to a touching point is within about this distance of it.
constexpr double kSampleSpacing = 0.006;

class RandomPlannerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    hand_ = new kinematics::HandModel(kinematics::LoadHand("barrett8"));
  }
  static void TearDownTestSuite() {
    delete hand_;
    hand_ = nullptr;
  }
  static kinematics::HandModel* hand_;
};
kinematics::HandModel* RandomPlannerTest::hand_ = nullptr;

// Independent re-check of an accepted grasp: each contact's link reaches the contact plane but
// not past it (its deepest hull vertex along the contact normal within 1 mm of the plane) and
// passes through the contact (a hull vertex, facet sample or the pad within 1 mm + the sample
// spacing of it), contacts on
// the surface within 0.5 mm, no link deeper than 1 mm, joints within limits, and the reported
// quality equal to a fresh EvaluateGraspQuality with the object's center and torque_scale.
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
    EXPECT_LE(std::abs(deepest), 1e-3) << c.finger;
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
    RandomPlannerOptions o;
    o.seed = 1;
    const PlanResult r = PlanRandom(object, VirtualPrimitive(object), *hand_, o);
    ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
    ASSERT_TRUE(r.grasp.has_value());
    ExpectAccepted(object, *hand_, *r.grasp, o.quality);
    EXPECT_GT(r.stats.quality_evaluations, 0);
    EXPECT_GE(r.stats.seeds_tried, 1);
    EXPECT_GT(r.stats.time_ms, 0.0);
  }
}

TEST_F(RandomPlannerTest, SameSeedSameResultDifferentSeedDiffers) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  const meshes::Primitive prim = VirtualPrimitive(object);
  RandomPlannerOptions o;
  o.seed = 7;
  const PlanResult a = PlanRandom(object, prim, *hand_, o);
  const PlanResult b = PlanRandom(object, prim, *hand_, o);
  ASSERT_TRUE(a.grasp && b.grasp);
  EXPECT_EQ(a.stats.quality_evaluations, b.stats.quality_evaluations);
  EXPECT_EQ(a.grasp->preform, b.grasp->preform);
  EXPECT_EQ(a.grasp->q, b.grasp->q);
  EXPECT_EQ(a.grasp->X_OH.matrix(), b.grasp->X_OH.matrix());
  o.seed = 8;
  const PlanResult c = PlanRandom(object, prim, *hand_, o);
  ASSERT_TRUE(c.grasp);
  EXPECT_NE(a.grasp->preform, c.grasp->preform);
}

TEST_F(RandomPlannerTest, RequestedTypeOnly) {
  const meshes::ObjectModel object = meshes::LoadObject("box:0.06,0.04,0.2");
  RandomPlannerOptions o;
  o.grasp_types = {taxonomy::GraspType::kThumbSupportedPinch};
  const PlanResult r = PlanRandom(object, VirtualPrimitive(object), *hand_, o);
  if (r.grasp) {
    EXPECT_EQ(r.grasp->type, taxonomy::GraspType::kThumbSupportedPinch);
  }
  o.grasp_types = {taxonomy::GraspType::kSpherical};  // not in Table 2 for a box
  EXPECT_THROW(PlanRandom(object, VirtualPrimitive(object), *hand_, o), std::invalid_argument);
}

// Three or four frictionless contacts can never be force closure (rank <= 4 < 6), so the
// planner exhausts its budget with no_force_closure, after exactly max_evaluations evaluations.
TEST_F(RandomPlannerTest, FrictionlessGivesNoForceClosure) {
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.035");
  RandomPlannerOptions o;
  o.quality.model = quality::ContactModel::kFrictionless;
  o.max_evaluations = 50;
  const PlanResult r = PlanRandom(object, VirtualPrimitive(object), *hand_, o);
  EXPECT_EQ(r.status, PlanStatus::kNoForceClosure);
  EXPECT_FALSE(r.grasp.has_value());
  EXPECT_EQ(r.stats.quality_evaluations, 50);
  EXPECT_FALSE(r.message.empty());
}

TEST_F(RandomPlannerTest, BadOptionsThrowNamingTheField) {
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.035");
  const meshes::Primitive prim = VirtualPrimitive(object);
  auto expect_throw = [&](RandomPlannerOptions o, const std::string& field) {
    try {
      PlanRandom(object, prim, *hand_, o);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  RandomPlannerOptions o;
  o.trials_per_type = 0;
  expect_throw(o, "trials_per_type");
  o = {};
  o.perturbation = 0;
  expect_throw(o, "perturbation");
  o = {};
  o.quality.friction = -1;
  expect_throw(o, "friction");
  o = {};
  o.time_limit_ms = -5;
  expect_throw(o, "time_limit_ms");
  o = {};
  o.max_evaluations = -1;
  expect_throw(o, "max_evaluations");
}

// The search loops' bounded penetration (exact_penetration = false) against the exact check on
// the same grasps pushed 0..6 mm into the object: the same verdict every time, the same
// penetration whenever it exceeds the limit, and never more than the exact value below it.
TEST_F(RandomPlannerTest, BoundedPenetrationKeepsTheVerdictAndTheExcess) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  const PlanResult r = PlanRandom(object, VirtualPrimitive(object), *hand_, RandomPlannerOptions{});
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
  kinematics::HandData data(*hand_);
  AcceptanceOptions exact;
  AcceptanceOptions bounded = exact;
  bounded.exact_penetration = false;
  int rejected = 0, accepted = 0;
  for (int k = 0; k <= 24; ++k) {
    for (size_t c = 0; c < r.grasp->contacts.size(); ++c) {
      PlannedGrasp g = *r.grasp;
      g.X_OH.translation() += 0.00025 * k * g.contacts[c].nhat_OC;
      const AcceptanceReport e = CheckAcceptance(object, *hand_, g, exact, &data);
      const AcceptanceReport b = CheckAcceptance(object, *hand_, g, bounded, &data);
      EXPECT_EQ(e.accepted, b.accepted) << k;
      EXPECT_EQ(e.penetration_ok, b.penetration_ok) << k;
      if (e.max_penetration_m > exact.max_penetration_m) {
        EXPECT_EQ(e.max_penetration_m, b.max_penetration_m) << k;  // same samples, same minimum
      } else {
        EXPECT_LE(b.max_penetration_m, e.max_penetration_m) << k;
      }
      (e.penetration_ok ? accepted : rejected)++;
    }
  }
  EXPECT_GT(rejected, 0);  // both sides of the limit were exercised
  EXPECT_GT(accepted, 0);
}

// Objects within a few tolerances across are unreachable at once, for both the rule itself and
// the planner; 5 mm (the floor at the default 1 mm tolerances) and above are planned normally.
TEST_F(RandomPlannerTest, ObjectWithinTheTolerancesIsUnreachable) {
  AcceptanceOptions ao;
  std::string why;
  EXPECT_TRUE(TooSmallForAcceptance(meshes::LoadObject("sphere:0.0005"), ao, &why));
  EXPECT_NE(why.find("mm across"), std::string::npos) << why;
  EXPECT_TRUE(TooSmallForAcceptance(meshes::LoadObject("sphere:0.00249"), ao, nullptr));
  EXPECT_FALSE(TooSmallForAcceptance(meshes::LoadObject("sphere:0.0025"), ao, nullptr));
  ao.max_reach_error_m = 1e-4;
  ao.max_penetration_m = 1e-4;  // tighter tolerances: a 1 mm ball is judged
  EXPECT_FALSE(TooSmallForAcceptance(meshes::LoadObject("sphere:0.0005"), ao, nullptr));
  const meshes::ObjectModel tiny = meshes::LoadObject("sphere:0.0005");
  const PlanResult r = PlanRandom(tiny, VirtualPrimitive(tiny), *hand_, RandomPlannerOptions{});
  EXPECT_EQ(r.status, PlanStatus::kUnreachable);
  EXPECT_FALSE(r.grasp.has_value());
  EXPECT_EQ(r.stats.quality_evaluations, 0);
}

// The acceptance check rejects each violated requirement of an accepted grasp on its own.
TEST_F(RandomPlannerTest, AcceptanceRejectsEachViolation) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  RandomPlannerOptions o;
  const PlanResult r = PlanRandom(object, VirtualPrimitive(object), *hand_, o);
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
  kinematics::HandData data(*hand_);
  AcceptanceOptions ao;
  EXPECT_TRUE(CheckAcceptance(object, *hand_, *r.grasp, ao, &data).accepted);
  // The whole hand moved 5 mm away from the object along the first contact's normal: that
  // contact's link no longer touches it (5 mm > 1 mm).
  PlannedGrasp away = *r.grasp;
  away.X_OH.translation() -= 0.005 * away.contacts[0].nhat_OC;
  const AcceptanceReport ra = CheckAcceptance(object, *hand_, away, ao, &data);
  EXPECT_FALSE(ra.reach_ok);
  EXPECT_GT(ra.max_reach_error_m, 1e-3);
  EXPECT_FALSE(ra.accepted);
  // Pushed 5 mm into the object: the contacting link penetrates (>= ~5 mm - tolerance > 1 mm).
  PlannedGrasp into = *r.grasp;
  into.X_OH.translation() += 0.005 * into.contacts[0].nhat_OC;
  const AcceptanceReport ri = CheckAcceptance(object, *hand_, into, ao, &data);
  EXPECT_FALSE(ri.penetration_ok);
  EXPECT_GT(ri.max_penetration_m, 1e-3);
  // A joint beyond its upper limit.
  PlannedGrasp limits = *r.grasp;
  limits.q[0] = hand_->q_upper()[0] + 0.1;
  EXPECT_FALSE(CheckAcceptance(object, *hand_, limits, ao, &data).limits_ok);
  // Not force closure.
  PlannedGrasp weak = *r.grasp;
  weak.quality.force_closure = false;
  weak.quality.J = -0.5;
  const AcceptanceReport rw = CheckAcceptance(object, *hand_, weak, ao, &data);
  EXPECT_FALSE(rw.accepted);
  EXPECT_EQ(rw.reason, "not force closure");
  // A table plane 0.5 m above the object's top: every link is below it.
  AcceptanceOptions table = ao;
  table.table = true;
  table.z_table = object.bounds().max().z() + 0.5;
  EXPECT_FALSE(CheckAcceptance(object, *hand_, *r.grasp, table, &data).table_ok);
}

// With a table under the object, an accepted grasp keeps every link above it.
TEST_F(RandomPlannerTest, TableKeepsHandAbove) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  RandomPlannerOptions o;
  o.acceptance.table = true;
  o.acceptance.z_table = object.bounds().min().z();
  const PlanResult r = PlanRandom(object, VirtualPrimitive(object), *hand_, o);
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
  kinematics::HandData data(*hand_);
  kinematics::ForwardKinematics(*hand_, r.grasp->q, &data, kinematics::FkLevel::kPoses);
  std::vector<kinematics::LinkDistance> d;
  kinematics::HandTableDistances(*hand_, data, r.grasp->X_OH, o.acceptance.z_table, &d);
  for (const kinematics::LinkDistance& ld : d) EXPECT_GE(ld.distance, -1e-3);
}

}  // namespace
}  // namespace trigrasp::planning

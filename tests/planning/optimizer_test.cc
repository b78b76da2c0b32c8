// Tests of the optimising planner. Every accepted grasp is
// re-checked through code paths independent of the planner: forward kinematics of the returned
// joints, the object's signed distance on every hull sample of every link, and the quality
// library on the returned contacts.

#include "planning/optimizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/acceptance.h"
#include "planning/plan_request.h"
#include "planning/realize.h"
#include "quality/grasp_quality.h"
#include "taxonomy/preform.h"
#include "tests/planning/planning_test_util.h"

namespace trigrasp::planning {
namespace {

using testing::Barrett8;

// Primitives sized like the paper's objects (a few centimetres, within the hand's span).
const std::vector<std::string>& PrimitiveSpecs() {
  // The 4 cm sphere is the benchmark's: its contact-only optimum is out of the fingers' reach,
  // so it needs the hand-aware θ search.
  static const std::vector<std::string> specs = {"sphere:0.04", "box:0.05,0.05,0.12",
                                                 "cylinder:0.035,0.14", "cone:0.045,0.02,0.14"};
  return specs;
}

// The acceptance limits, recomputed without the planner's checker.
void ExpectAcceptedIndependently(const meshes::ObjectModel& object,
                                 const kinematics::HandModel& hand, const PlannedGrasp& g,
                                 const PlanRequest& request) {
  ASSERT_EQ(g.q.size(), hand.num_dofs());
  // Joint limits (exactly: the planner clamps to them).
  for (int i = 0; i < hand.num_dofs(); ++i) {
    EXPECT_GE(g.q[i], hand.q_lower()[i]);
    EXPECT_LE(g.q[i], hand.q_upper()[i]);
  }
  kinematics::HandData data(hand);
  kinematics::ForwardKinematics(hand, g.q, &data, kinematics::FkLevel::kPoses);
  std::vector<quality::Contact> contacts;
  for (const GraspContact& c : g.contacts) {
    // Reach (with the project's reading that a pad's link touches the contact where
    // its hull meets it — LinkTouchPoint): the contact lies on the boundary of the
    // link's convex hull to 1 mm. Independently: the largest signed facet-plane distance of the
    // contact (link frame) is the polytope's signed distance wherever the nearest feature is a
    // face, and a lower bound near edges, so |value| <= 1 mm is the check.
    const int link = hand.pad(c.pad).link;
    const Eigen::Vector3d p_L = (g.X_OH * data.X_HL[link]).inverse() * c.p_OC;
    const Eigen::Matrix4Xd& planes = hand.link(link).hull.planes;
    double plane_distance = -std::numeric_limits<double>::infinity();
    for (int f = 0; f < planes.cols(); ++f) {
      plane_distance = std::max(plane_distance, planes.col(f).head<3>().dot(p_L) + planes(3, f));
    }
    EXPECT_LE(std::abs(plane_distance), 1e-3) << c.finger;
    EXPECT_LE(std::abs(object.SignedDistance(c.p_OC).distance), 5e-4) << c.finger;  // on surface
    EXPECT_NEAR(c.nhat_OC.norm(), 1.0, 1e-9);
    contacts.push_back({c.p_OC, c.nhat_OC});
  }
  // Penetration: every hull sample of every link, not the planner's subsample.
  double deepest = std::numeric_limits<double>::infinity();
  for (int l = 0; l < hand.num_links(); ++l) {
    const kinematics::LinkHull& hull = hand.link(l).hull;
    const Eigen::Isometry3d X_OL = g.X_OH * data.X_HL[l];
    for (int s = 0; s < hull.samples.cols(); ++s) {
      deepest = std::min(
          deepest, object.SignedDistance(X_OL * Eigen::Vector3d(hull.samples.col(s))).distance);
    }
    if (request.acceptance.table) {
      for (int v = 0; v < hull.vertices.cols(); ++v) {
        EXPECT_GE((X_OL * Eigen::Vector3d(hull.vertices.col(v))).z(),
                  object.bounds().min().z() - 1e-3);
      }
    }
  }
  EXPECT_GE(deepest, -1e-3);
  // Self-collision: no two fingers (or a finger and the palm) overlapping beyond the limit.
  EXPECT_LE(testing::DeepestSelfOverlap(hand, g.q), request.acceptance.max_penetration_m);
  testing::ExpectEveryTouchingLinkHoldsAContact(object, hand, g,
                                                request.acceptance.max_surface_distance_m);
  // Quality library on the returned contacts: force closure, and the reported numbers.
  const quality::QualityOptions& q = request.quality;
  quality::WrenchFrame f;
  f.center = object.center();
  f.torque_scale = object.torque_scale();
  const quality::GraspQuality gq = quality::EvaluateGraspQuality(contacts, q, f);
  EXPECT_TRUE(gq.force_closure);
  EXPECT_GT(gq.J, 0.0);
  // Same inputs, same deterministic code: equal to rounding.
  EXPECT_NEAR(gq.J_normalized, g.quality.J_normalized, 1e-12);
}

class PrimitiveOptimizerTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PrimitiveOptimizerTest, ReturnsAnAcceptedGrasp) {
  const meshes::ObjectModel object = meshes::LoadObject(GetParam());
  const PlanRequest request = MakePlanRequest(object, Barrett8());
  const OptimizerResult r = PlanOptimize(request);
  ASSERT_TRUE(r.is_success()) << r.plan.message << " | " << r.summary.BriefReport();
  ASSERT_TRUE(r.plan.grasp.has_value());
  ExpectAcceptedIndependently(object, Barrett8(), *r.plan.grasp, request);
  EXPECT_EQ(r.plan.stats.seeds_tried, r.summary.chains);
  EXPECT_GT(r.plan.stats.quality_evaluations, 0);
  EXPECT_FALSE(r.get_backend_details<opt::NloptBackend>().empty());
}

// The optimiser against 1,000 random preform samples of the same grasp type, each realised by
// the same IK and judged by the same acceptance check: its J is at least the best accepted one.
TEST_P(PrimitiveOptimizerTest, BeatsTheBestOfAThousandRandomSamples) {
  const meshes::ObjectModel object = meshes::LoadObject(GetParam());
  const kinematics::HandModel& hand = Barrett8();
  const PlanRequest request = MakePlanRequest(object, hand);
  const OptimizerResult r = PlanOptimize(request);
  ASSERT_TRUE(r.is_success()) << r.plan.message;
  const taxonomy::GraspType type = r.plan.grasp->type;
  const std::vector<taxonomy::Preform> preforms =
      taxonomy::MakePreforms(request.virtual_primitive, {type}, taxonomy::ComputeHandLayout(hand));
  ASSERT_FALSE(preforms.empty());
  quality::QualityOptions q;
  AcceptanceOptions a;
  kinematics::HandData data(hand);
  const kinematics::SelfCollisionChecker self = MakeAcceptanceSelfChecker(hand);
  std::mt19937_64 rng(12345);
  double best_random = -std::numeric_limits<double>::infinity();
  int accepted = 0;
  for (int i = 0; i < 1000; ++i) {
    const taxonomy::Preform& pf = preforms[rng() % preforms.size()];
    taxonomy::PreformVector theta = pf.central();
    for (int j = 0; j < pf.num_params(); ++j) {
      theta[j] = std::uniform_real_distribution<double>(pf.lower()[j], pf.upper()[j])(rng);
    }
    taxonomy::PreformContacts pc;
    if (pf.ComputeContacts(object, theta, &pc) != taxonomy::PreformStatus::kOk) continue;
    // The realised grasp keeps these contacts, so its J is theirs: realise (IK, the costly part)
    // only the samples that would improve on the best so far.
    std::vector<quality::Contact> cs;
    for (int c = 0; c < pc.count; ++c) cs.push_back(pc.contacts[c].contact);
    quality::WrenchFrame f{object.center(), object.torque_scale()};
    if (!(quality::EvaluateGraspQuality(cs, q, f).J > best_random)) continue;
    kinematics::IkResult ik;
    PlannedGrasp g = RealizeGrasp(hand, pf, theta, pc, {}, &data, &ik);
    g.quality = ReportedQuality(object, g, q);
    if (!(g.quality.J > best_random)) continue;  // only a better one needs the full check
    if (CheckAcceptance(object, hand, self, g, a, &data).accepted) {
      best_random = g.quality.J;
      ++accepted;
    }
  }
  // The comparison needs a real best: uniform samples of the returned type are mostly accepted
  // on these primitives (measured with this stream: 506-947 of the 1000, i.e. 50-95 %, of which
  // 6-12 improve on the best so far), so none accepted means the realisation or the acceptance
  // check broke, not bad luck.
  ASSERT_GE(accepted, 1) << "no random sample was accepted";
  EXPECT_GT(best_random, 0.0);  // accepted grasps are force closure
  // Ties are common (symmetric optima, e.g. J = 3 on a box): compare with a 1e-9 relative slack.
  EXPECT_GE(r.plan.grasp->quality.J, best_random * (1 - 1e-9))
      << "best of " << accepted << " improving accepted random samples";
}

INSTANTIATE_TEST_SUITE_P(Primitives, PrimitiveOptimizerTest, ::testing::ValuesIn(PrimitiveSpecs()));

TEST(OptimizerTest, ObjectLargerThanTheHandSpanIsUnreachableQuickly) {
  // A 0.5 m sphere: the fingertips cannot span it.
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.25");
  const OptimizerResult r = PlanOptimize(MakePlanRequest(object, Barrett8()));
  EXPECT_EQ(r.plan.status, PlanStatus::kUnreachable) << r.plan.message;
  EXPECT_FALSE(r.plan.grasp.has_value());
  // No hang: the search ends by its own rule without a limit (at most unlimited_max_evaluations
  // quality evaluations for the explorer, 800 measured, and rescue_max_evaluations for the
  // Ipopt stage from its closest rejected realisations), counted in work, not in time, so a slow
  // (sanitizer) build gives the same answer.
  const OptimizerOptions o;
  EXPECT_LE(r.plan.stats.quality_evaluations,
            o.unlimited_max_evaluations + o.rescue_max_evaluations);
  EXPECT_GT(r.plan.stats.quality_evaluations, 0);
}

TEST(OptimizerTest, GraspTypeNotAllowedByThePrimitiveIsRefused) {
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.04");
  PlanRequest request = MakePlanRequest(object, Barrett8());
  request.grasp_types = {taxonomy::GraspType::kPinch};  // Table 2: a sphere allows no pinch
  try {
    PlanOptimize(request);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "grasp_types: pinch is not allowed for the object's primitive (sphere, paper "
              "Table 2)");
  }
}

TEST(OptimizerTest, TimeLimitIsHonouredWithinTenPercentOrTwoRealisations) {
  // Not interruptible: a mesh's virtual-primitive fit (before the first time check, tens of ms
  // on a YCB scan) and one realisation (IK and acceptance, ~5-40 ms on a loaded machine, over
  // 100 ms under a sanitizer); the machine running the tests may deschedule us for ~100 ms. So
  // the limits tested are 400 ms on an analytic object and 1 s on a scan, and the overshoot
  // allowed is 10 % of the limit or two realisations at the run's own mean cost per realisation
  // (its time over its realisations, which bounds the mean from above), whichever is larger.
  const meshes::ObjectModel cylinder = meshes::LoadObject("cylinder:0.035,0.14");
  const meshes::ObjectModel scan =
      meshes::LoadObject(std::string(TRIGRASP_SOURCE_DIR) + "/meshes/data/ycb/003_cracker_box.obj");
  for (const double limit_ms : {400.0, 1000.0}) {
    const meshes::ObjectModel& object = limit_ms < 500 ? cylinder : scan;
    PlanRequest request = MakePlanRequest(object, Barrett8());
    request.budget.time_limit_ms = limit_ms;
    OptimizerOptions o;  // with a limit the search runs until it binds
    const auto t0 = std::chrono::steady_clock::now();
    const OptimizerResult r = PlanOptimize(request, o);
    const double wall_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_GE(r.summary.realizations, 1) << r.summary.BriefReport();
    const double per_realisation =
        r.plan.stats.time_ms / static_cast<double>(r.summary.realizations);
    EXPECT_LE(r.plan.stats.time_ms, limit_ms + std::max(0.10 * limit_ms, 2 * per_realisation))
        << r.summary.BriefReport();
    // The caller's wall clock agrees with the report (generous: on a loaded 2-core machine one
    // descheduling between the two clock reads costs ~100 ms).
    EXPECT_LE(wall_ms, r.plan.stats.time_ms + 300.0);
  }
}

TEST(OptimizerTest, EvaluationLimitIsHonoured) {
  // Every quality evaluation counts (samples, NLopt points and NLP evaluations alike); the
  // search goes on until the count ends exactly at the limit.
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.04");
  for (const long limit : {25L, 60L, 150L}) {
    PlanRequest request = MakePlanRequest(object, Barrett8());
    request.budget.max_evaluations = limit;
    request.budget.time_limit_ms = 30000;  // never binds
    const OptimizerResult r = PlanOptimize(request);
    EXPECT_EQ(r.plan.stats.quality_evaluations, limit) << r.summary.BriefReport();
    EXPECT_TRUE(r.summary.evaluation_limit_hit);
    EXPECT_FALSE(r.summary.time_limit_hit);
    // 60 evaluations are enough for the sampler to find an accepted grasp of the sphere.
    if (limit >= 60) {
      EXPECT_TRUE(r.is_success()) << limit << ": " << r.plan.message;
    }
  }
}

TEST(OptimizerTest, SameSeedSameAnswerAndThreadsAgreeWithSequentialRuns) {
  const meshes::ObjectModel a = meshes::LoadObject("sphere:0.045");
  const meshes::ObjectModel b = meshes::LoadObject("cylinder:0.035,0.14");
  const PlanRequest ra = MakePlanRequest(a, Barrett8()), rb = MakePlanRequest(b, Barrett8());
  const OptimizerResult sa = PlanOptimize(ra);
  const OptimizerResult sb = PlanOptimize(rb);
  OptimizerResult ta, tb;
  std::thread th1([&] { ta = PlanOptimize(ra); });
  std::thread th2([&] { tb = PlanOptimize(rb); });
  th1.join();
  th2.join();
  for (const auto& [seq, par] : {std::pair{&sa, &ta}, std::pair{&sb, &tb}}) {
    ASSERT_EQ(seq->plan.status, par->plan.status);
    ASSERT_EQ(seq->plan.grasp.has_value(), par->plan.grasp.has_value());
    if (!seq->plan.grasp) continue;
    // Bit-identical: no shared mutable state, deterministic per seed.
    EXPECT_EQ(seq->plan.grasp->quality.J, par->plan.grasp->quality.J);
    EXPECT_EQ(seq->plan.grasp->q, par->plan.grasp->q);
    EXPECT_TRUE(seq->plan.grasp->X_OH.matrix() == par->plan.grasp->X_OH.matrix());
    EXPECT_EQ(seq->plan.stats.quality_evaluations, par->plan.stats.quality_evaluations);
  }
}

// The anytime trace: J strictly increases, times and evaluation counts do not decrease, every
// point is within the call, and the last point is the returned grasp (its J from the
// ray-shooting LP, the returned one from the quality library's full evaluation of the same
// contacts: the same number up to the LP's round-off).
TEST(OptimizerTest, ProgressTraceIsMonotoneAndEndsAtTheReturnedGrasp) {
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.04");
  std::vector<PlanProgress> trace;
  PlanRequest request = MakePlanRequest(object, Barrett8());
  request.budget.time_limit_ms = 300;  // includes the anytime continuation
  request.on_progress = [&](const PlanProgress& p) { trace.push_back(p); };
  const OptimizerResult r = PlanOptimize(request);
  ASSERT_TRUE(r.is_success()) << r.plan.message;
  ASSERT_FALSE(trace.empty());
  for (size_t i = 1; i < trace.size(); ++i) {
    EXPECT_GT(trace[i].J, trace[i - 1].J);
    EXPECT_GE(trace[i].time_ms, trace[i - 1].time_ms);
    EXPECT_GE(trace[i].evaluations, trace[i - 1].evaluations);
  }
  EXPECT_LE(trace.back().time_ms, r.plan.stats.time_ms);
  EXPECT_LE(trace.back().evaluations, r.plan.stats.quality_evaluations);
  if (std::isinf(trace.back().J)) {
    EXPECT_EQ(trace.back().J, r.plan.grasp->quality.J);  // P = O: both LPs report J = +∞
  } else {
    EXPECT_NEAR(trace.back().J, r.plan.grasp->quality.J, 1e-9 * std::max(1.0, trace.back().J));
  }
}

// With a time limit the planner keeps searching until the limit (anytime continuation): J is at
// least the no-limit answer's, which is where its trace passes first (same seed, same stream
// up to that point), and the limit still holds.
TEST(OptimizerTest, TimeLimitBuysAtLeastTheUnlimitedAnswer) {
  const meshes::ObjectModel object = meshes::LoadObject("cone:0.045,0.02,0.14");
  PlanRequest request = MakePlanRequest(object, Barrett8());
  const OptimizerResult unlimited = PlanOptimize(request);
  ASSERT_TRUE(unlimited.is_success()) << unlimited.plan.message;
  // Room beyond the pipeline.
  request.budget.time_limit_ms = 1.5 * unlimited.plan.stats.time_ms + 200;
  const OptimizerResult limited = PlanOptimize(request);
  ASSERT_TRUE(limited.is_success()) << limited.plan.message;
  ExpectAcceptedIndependently(object, Barrett8(), *limited.plan.grasp, request);
  EXPECT_GE(limited.plan.grasp->quality.J, unlimited.plan.grasp->quality.J * (1 - 1e-12));
  EXPECT_GT(limited.plan.stats.quality_evaluations, unlimited.plan.stats.quality_evaluations);
  EXPECT_LE(limited.plan.stats.time_ms, 1.10 * request.budget.time_limit_ms);
}

// The Ipopt stage alone after the sampler runs end to end: every solve reports a real Ipopt status
// and an iteration count within the cap, the counters agree with the per-solve records, and
// whatever is returned passes the independent check.
TEST(OptimizerTest, IpoptStageRunsEndToEnd) {
  for (const char* spec : {"cone:0.045,0.02,0.14", "cylinder:0.035,0.14"}) {
    const meshes::ObjectModel object = meshes::LoadObject(spec);
    const PlanRequest request = MakePlanRequest(object, Barrett8());
    OptimizerOptions o;
    o.stages = ParseStages("ipopt");
    const OptimizerResult r = PlanOptimize(request, o);
    ASSERT_TRUE(r.is_success()) << spec << ": " << r.plan.message;
    EXPECT_TRUE(r.get_backend_details<opt::NloptBackend>().empty());
    const auto& solves = r.get_backend_details<opt::IpoptBackend>();
    ASSERT_FALSE(solves.empty()) << r.summary.BriefReport();
    EXPECT_EQ(static_cast<int>(solves.size()), r.summary.ipopt_solves);
    EXPECT_EQ(static_cast<int>(r.polishes.size()), r.summary.ipopt_polishes);
    long iterations = 0;
    for (const opt::IpoptBackendDetails& d : solves) {
      EXPECT_NE(d.application_status, -199) << d.status_name;  // Ipopt set it
      EXPECT_TRUE(d.message.empty()) << d.message;             // nothing threw
      EXPECT_GE(d.iterations, 0);
      EXPECT_LE(d.iterations, o.ipopt_max_iterations);
      iterations += d.iterations;
    }
    EXPECT_EQ(iterations, r.summary.ipopt_iterations);
    ExpectAcceptedIndependently(object, Barrett8(), *r.plan.grasp, request);
  }
}

// Reach held to 0.1 mm: inverse kinematics stops refining a pad once its link touches within
// 0.1 mm of the contact, and on the 3 cm cylinder no realisation of the explored spherical
// preforms passes (the closest leaves a pad 0.115 mm off). With nothing accepted, the Ipopt stage
// starts from the closest rejected realisations and moves preform, wrist and joints together
// under rows that hold each pad on its contact; without those starts the plan stays unreachable,
// so the accepted grasp is theirs.
TEST(OptimizerTest, IpoptStageRescuesAHandWhoseRealisationsAllMiss) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  PlanRequest request = MakePlanRequest(object, Barrett8(), {taxonomy::GraspType::kSpherical});
  request.acceptance.max_reach_error_m = 1e-4;
  OptimizerOptions without;
  without.rescue_starts = 0;
  const OptimizerResult before = PlanOptimize(request, without);
  EXPECT_EQ(before.plan.status, PlanStatus::kUnreachable) << before.plan.message;
  const OptimizerResult r = PlanOptimize(request);
  ASSERT_TRUE(r.is_success()) << r.plan.message << " | " << r.summary.BriefReport();
  EXPECT_EQ(r.summary.origin, GraspOrigin::kIpopt);
  EXPECT_GE(r.summary.ipopt_polishes, 1);
  ExpectAcceptedIndependently(object, Barrett8(), *r.plan.grasp, request);
}

TEST(OptimizerTest, StagesParseAndName) {
  EXPECT_EQ(StagesName(ParseStages("nlopt,ipopt")), "nlopt,ipopt");
  EXPECT_EQ(StagesName(ParseStages("ipopt,nlopt")), "nlopt,ipopt");
  EXPECT_EQ(StagesName(ParseStages("ipopt")), "ipopt");
  EXPECT_EQ(StagesName(ParseStages("nlopt")), "nlopt");
  EXPECT_EQ(StagesName(ParseStages("none")), "none");
  EXPECT_EQ(StagesName(OptimizerStages{}), "nlopt,ipopt");  // the default
  for (const char* bad : {"", "bobyqa", "nlopt,", "none,ipopt"}) {
    try {
      ParseStages(bad);
      ADD_FAILURE() << "no throw for '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("stages: unknown stage '", 0), 0u) << e.what();
    }
  }
}

TEST(OptimizerTest, InvalidOptionsNameTheField) {
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.04");
  const PlanRequest good = MakePlanRequest(object, Barrett8());
  auto expect_throw = [&](const PlanRequest& request, const OptimizerOptions& o,
                          const std::string& message) {
    try {
      PlanOptimize(request, o);
      ADD_FAILURE() << "no throw for " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u) << e.what();
    }
  };
  PlanRequest request = good;
  request.quality.friction = -0.1;
  expect_throw(request, {}, "friction: ");
  request = good;
  request.quality.cone_edges = 65;  // the optimiser's own limit
  expect_throw(request, {}, "optimizer: cone_edges");
  OptimizerOptions o;
  o.nlopt_evaluations = 0;
  expect_throw(good, o, "optimizer: nlopt_evaluations");
  o = {};
  o.ipopt_max_iterations = 0;
  expect_throw(good, o, "optimizer: ipopt_max_iterations");
  o = {};
  o.improve_share = 1.5;
  expect_throw(good, o, "optimizer: improve_share");
  o = {};
  o.rescue_max_evaluations = -1;
  expect_throw(good, o, "optimizer: rescue_max_evaluations");
  o = {};
  o.unlimited_closing_only_max_realizations = o.unlimited_closing_only_realizations - 1;
  expect_throw(good, o, "optimizer: unlimited_closing_only_max_realizations");
}

// The NLP's margin is the point-with-friction LP: with another contact model the Ipopt stage is
// skipped and the plan still succeeds on the other stages.
TEST(OptimizerTest, IpoptStageIsSkippedForOtherContactModels) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.035,0.14");
  PlanRequest request = MakePlanRequest(object, Barrett8());
  request.quality.model = quality::ContactModel::kSoftFinger;
  const OptimizerResult r = PlanOptimize(request);
  ASSERT_TRUE(r.is_success()) << r.plan.message;
  EXPECT_EQ(r.summary.ipopt_polishes, 0);
}

}  // namespace
}  // namespace trigrasp::planning

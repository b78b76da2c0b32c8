// The message of a plan is what a user reads when a grasp was not found: a sentence about the
// object, the hand or the request. Hard requests (tiny and huge objects, a grasp type the hand
// cannot do on an object, no friction, one evaluation, 1 ms, a flat object on a table, a needle),
// both planners: no message carries an identifier of the code (a snake_case token such as an
// enum's name, or a kEnumerator), and none contradicts its status.

#include "planning/internal/plan_messages.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/planner.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::planning {
namespace {

struct HardRequest {
  const char* object;
  std::vector<taxonomy::GraspType> types;
  double friction = 0.5;
  long max_evaluations = 400;  // bounded work: the budget, not the clock, ends most searches
  double time_limit_ms = 0;
  bool table = false;
};

// What a message of each status must not say (the contradictions seen: "force-closure contacts
// were found ... (last: contacts not force closure)").
void ExpectConsistent(PlanStatus status, const std::string& m) {
  const bool says_no_fc = m.find("not force closure") != std::string::npos ||
                          m.find("no force-closure") != std::string::npos ||
                          m.find("none of the contact sets") != std::string::npos;
  switch (status) {
    case PlanStatus::kSuccess:
      EXPECT_NE(m.find("grasp accepted"), std::string::npos);
      break;
    case PlanStatus::kNoForceClosure:
      EXPECT_EQ(m.find("accepted ("), std::string::npos);
      EXPECT_EQ(m.find("contacts were found"), std::string::npos);
      break;
    case PlanStatus::kUnreachable:
      EXPECT_FALSE(says_no_fc);
      EXPECT_EQ(m.find("grasp accepted"), std::string::npos);
      break;
    case PlanStatus::kTimeLimit:
      EXPECT_NE(m.find("time limit"), std::string::npos);
      break;
  }
}

TEST(PlanMessages, HardRequestsGiveSentencesThatAgreeWithTheStatus) {
  using taxonomy::GraspType;
  const std::vector<HardRequest> requests = {
      {"sphere:0.001", {}},                                    // too small for the checks
      {"box:1,1,1", {}},                                       // far wider than the hand
      {"sphere:0.2", {}, 0.5, 100},                            // wider than the hand
      {"sphere:0.035", {GraspType::kPalmSupportedPinch}},      // the hand wraps it
      {"cone:0.04,0,0.15", {GraspType::kPalmSupportedPinch}},  // not this sharp cone
      {"sphere:0.04", {}, 0.0},                                // no friction
      {"cup", {}, 0.5, 1},                                     // one evaluation
      {"cup", {}, 0.5, 5},                                     // five
      {"flask", {}, 0.5, 0, 1.0},                              // 1 ms
      {"box:0.2,0.2,0.01", {}, 0.5, 400, 0, true},             // flat object on a table
      {"cylinder:0.1,0.002", {}, 0.5, 400, 0, true},           // a disc on a table
      {"cylinder:0.002,0.2", {}},                              // a needle
      {"cylinder:0.03,0.12", {GraspType::kThumbSupportedPinch}, 0.5, 50},
  };
  // Identifiers of the code: snake_case tokens (enum names such as ray_missed, time_limit,
  // thumb_supported_pinch) and kEnumerators.
  const std::regex identifier(R"(\b[A-Za-z0-9]+_[A-Za-z0-9_]+\b|\bk[A-Z][A-Za-z]+\b)");
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  int statuses_seen[4] = {0, 0, 0, 0};
  for (const HardRequest& hr : requests) {
    const meshes::ObjectModel object = meshes::LoadObject(hr.object);
    PlanRequest request = MakePlanRequest(object, hand, hr.types);
    request.quality.friction = hr.friction;
    request.budget.max_evaluations = hr.max_evaluations;
    request.budget.time_limit_ms = hr.time_limit_ms;
    request.acceptance.table = hr.table;
    for (PlannerKind planner : {PlannerKind::kOptimize, PlannerKind::kRandom}) {
      PlannerOptions options;
      options.planner = planner;
      const PlanResult r = Plan(request, options);
      const std::string& m = r.message;
      SCOPED_TRACE(std::string(hr.object) + ", " + std::string(PlannerKindName(planner)) + ": " +
                   std::string(PlanStatusName(r.status)) + ": " + m);
      ++statuses_seen[static_cast<int>(r.status)];
      EXPECT_FALSE(m.empty());
      EXPECT_EQ(m.find('\n'), std::string::npos);
      std::smatch token;
      EXPECT_FALSE(std::regex_search(m, token, identifier)) << "identifier: " << token.str();
      ExpectConsistent(r.status, m);
    }
  }
  // The set reaches the failure statuses (else it would check little).
  EXPECT_GT(statuses_seen[static_cast<int>(PlanStatus::kSuccess)], 0);
  EXPECT_GT(statuses_seen[static_cast<int>(PlanStatus::kNoForceClosure)], 0);
  EXPECT_GT(statuses_seen[static_cast<int>(PlanStatus::kUnreachable)], 0);
}

// Loading and fitting count against the time limit: a budget already used up gives time_limit at
// once, and the message names the limit and what loading and fitting took.
TEST(PlanMessages, TimeLimitUsedUpBeforePlanningSaysSo) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  PlanRequest request = MakePlanRequest(object, hand);
  request.budget.time_limit_ms = 300;
  request.budget.spent_ms = 320;
  for (PlannerKind planner : {PlannerKind::kOptimize, PlannerKind::kRandom}) {
    PlannerOptions options;
    options.planner = planner;
    const PlanResult r = Plan(request, options);
    EXPECT_EQ(r.status, PlanStatus::kTimeLimit) << r.message;
    EXPECT_EQ(r.message,
              "the time limit of 300 ms ran out before any grasp was accepted (loading and "
              "fitting took 320 ms of it)");
    EXPECT_LT(r.stats.time_ms, 200.0);  // the planner stopped at once (1 us of budget left)
  }
}

// Every failed check is named with its measured value and limit, worst first (measured / limit):
// a reach failure and the penetration of the same grasp are reported together.
TEST(PlanMessages, ViolationSentenceNamesEveryFailedCheckWorstFirst) {
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  const AcceptanceOptions options;  // 1 mm reach and penetration, 0.5 mm surface
  AcceptanceReport r;
  r.max_reach_error_m = 2e-3;       // 2 x its limit
  r.max_penetration_m = 3e-3;       // 3 x
  r.max_surface_distance_m = 4e-4;  // within
  Eigen::VectorXd q = hand.q_reference();
  double worst = 0;
  EXPECT_EQ(internal::ViolationSentence(r, options, hand, q, &worst),
            "a link penetrates the object by 3.000 mm (limit 1.000 mm) and a pad is 2.000 mm "
            "from its contact (limit 1.000 mm)");
  EXPECT_DOUBLE_EQ(worst, 3.0);
  // Two fingers overlapping by 1.5 mm: the same limit as penetration, between the two.
  r.max_self_penetration_m = 1.5e-3;
  EXPECT_EQ(internal::ViolationSentence(r, options, hand, q, &worst),
            "a link penetrates the object by 3.000 mm (limit 1.000 mm), a pad is 2.000 mm from "
            "its contact (limit 1.000 mm) and two links of the hand overlap by 1.500 mm (limit "
            "1.000 mm)");
  r.max_self_penetration_m = 0;
  // A joint 0.1 rad past its upper limit: 0.1 / joint_limit_tolerance, far the worst.
  q[0] = hand.q_upper()[0] + 0.1;
  const std::string s = internal::ViolationSentence(r, options, hand, q, &worst);
  EXPECT_EQ(s.rfind("joint " + hand.dof_names()[0] + " is 0.1 rad outside its limits, ", 0), 0u)
      << s;
  EXPECT_NEAR(worst, 0.1 / options.joint_limit_tolerance, 1e-6 * worst);
  // Nothing failed: no sentence.
  AcceptanceReport ok;
  EXPECT_EQ(internal::ViolationSentence(ok, options, hand, hand.q_reference(), &worst), "");
  EXPECT_EQ(worst, 0.0);
}

// The message names the closest grasp (smallest worst violation), not the last one offered.
TEST(PlanMessages, UnreachableNamesTheClosestGraspTypeNotTheLastTried) {
  using taxonomy::GraspType;
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  const AcceptanceOptions options;
  const Eigen::VectorXd q = hand.q_reference();
  internal::ClosestRejection closest;
  EXPECT_TRUE(closest.empty());
  AcceptanceReport far, near, tie;
  far.max_reach_error_m = 30e-3;
  near.max_reach_error_m = 1.5e-3;
  near.max_penetration_m = 1.2e-3;
  tie.max_penetration_m = 1.5e-3;  // ties the pinch's worst: the first offered stays
  closest.Offer(GraspType::kSpherical, far, options, hand, q);
  closest.Offer(GraspType::kPinch, near, options, hand, q);
  closest.Offer(GraspType::kThumbSupportedPinch, tie, options, hand, q);
  closest.Offer(GraspType::kPalmSupportedPinch, far, options, hand, q);
  EXPECT_EQ(closest.type(), GraspType::kPinch);
  EXPECT_DOUBLE_EQ(closest.worst(), 1.5);
  EXPECT_EQ(internal::UnreachableMessage(closest),
            "force-closure contacts were found, but no placement of the hand on them passed the "
            "acceptance check; the closest was a pinch grasp, where a pad is 1.500 mm from its "
            "contact (limit 1.000 mm) and a link penetrates the object by 1.200 mm (limit "
            "1.000 mm)");
}

// End to end: barrett8 on a 5 cm cube with reach held to 0.01 mm (inverse kinematics stops
// refining at 0.1 mm, so no realisation within 300 quality evaluations passes, seed 1) gets a
// message naming a grasp type and the measured values of its violations, from both planners.
TEST(PlanMessages, UnreachablePlanNamesTheClosestGraspAndItsMeasures) {
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  const meshes::ObjectModel object = meshes::LoadObject("box:0.05,0.05,0.05");
  PlanRequest request = MakePlanRequest(object, hand);
  request.budget.max_evaluations = 300;
  request.acceptance.max_reach_error_m = 1e-5;
  const std::regex closest(
      R"(; the closest was a (pinch|thumb-supported pinch) grasp, where (a pad is|a link )"
      R"(penetrates the object by|a contact is|joint) .*\(limit [0-9.]+ mm\))");
  for (PlannerKind planner : {PlannerKind::kOptimize, PlannerKind::kRandom}) {
    PlannerOptions options;
    options.planner = planner;
    const PlanResult r = Plan(request, options);
    SCOPED_TRACE(std::string(PlannerKindName(planner)) + ": " + r.message);
    ASSERT_EQ(r.status, PlanStatus::kUnreachable);
    EXPECT_TRUE(std::regex_search(r.message, closest));
  }
}

}  // namespace
}  // namespace trigrasp::planning

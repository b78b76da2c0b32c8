// Realisation by closing: CloseFingers stops each closing joint at the first touch (backing it off
// clears the object, closing it further digs in) and on a thin wall; the palm-supported pinch, and
// every grasp of a hand whose fingers only wrap, realised that way, are accepted by both planners
// with at least two fingers touching.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_collision.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "planning/plan_request.h"
#include "planning/planner.h"
#include "planning/realize.h"
#include "tests/planning/planning_test_util.h"

namespace trigrasp::planning {
namespace {

using testing::Barrett8;

// Smallest signed distance to the object of the links a dof moves (the measure CloseFingers and
// acceptance use), at q.
double MovedLinksDistance(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                          const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& q, int dof) {
  kinematics::HandData data(hand);
  kinematics::ForwardKinematics(hand, q, &data, kinematics::FkLevel::kPoses);
  std::vector<char> moved(hand.num_links(), 0);
  double d = std::numeric_limits<double>::infinity();
  kinematics::HandObjectOptions options;
  for (int l = 0; l < hand.num_links(); ++l) {
    const int j = hand.link(l).joint;
    moved[l] = (j >= 0 && hand.joint_dof()[j] == dof && hand.joint_multiplier()[j] != 0) ||
               (hand.link(l).parent >= 0 && moved[hand.link(l).parent]);
    if (!moved[l] || hand.link(l).hull.empty()) continue;
    d = std::min(d, kinematics::LinkObjectDistance(hand, data, X_OH, object, l, options).distance);
  }
  return d;
}

// The hand with its palm pad on the top pole of a ball of radius r centred at the origin, the
// pad normal pointing down into it.
Eigen::Isometry3d PalmOnPole(const kinematics::HandModel& hand, double r) {
  kinematics::HandData data(hand);
  kinematics::ForwardKinematics(hand, hand.q_reference(), &data, kinematics::FkLevel::kPoses);
  const kinematics::PadKinematics& pad = data.pads[static_cast<int>(kinematics::PadId::kPalm)];
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.linear() =
      Eigen::Quaterniond::FromTwoVectors(pad.nhat_HP, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_OH.translation() = Eigen::Vector3d(0, 0, r) - X_OH.linear() * pad.p_HP;
  return X_OH;
}

TEST(CloseFingers, EachClosingJointStopsAtItsFirstTouch) {
  const kinematics::HandModel& hand = Barrett8();
  const double r = 0.04;
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.04");
  const Eigen::Isometry3d X_OH = PalmOnPole(hand, r);
  const RealizeOptions options;
  kinematics::HandData data(hand);
  // Open hand: every flex dof at the limit it opens towards.
  Eigen::VectorXd open = hand.q_reference();
  std::vector<int> flex_dofs;
  for (const kinematics::Finger& f : hand.fingers()) {
    for (std::size_t k = 0; k < f.flex_joints.size(); ++k) {
      const int j = f.flex_joints[k];
      const int dof = hand.joint_dof()[j];
      const int dir = hand.joint_multiplier()[j] > 0 ? f.closing_signs[k] : -f.closing_signs[k];
      open[dof] = dir > 0 ? hand.q_lower()[dof] : hand.q_upper()[dof];
      flex_dofs.push_back(dof);
    }
  }
  ASSERT_EQ(flex_dofs.size(), 6u);  // barrett8: two independent flex joints per finger
  const Eigen::VectorXd q = CloseFingers(object, hand, nullptr, X_OH, open, options, &data);
  ASSERT_TRUE(hand.WithinLimits(q, 1e-12));
  for (const int dof : flex_dofs) {
    SCOPED_TRACE("dof " + hand.dof_names()[dof]);
    // On a 4 cm ball under the palm every joint closes onto it, none reaches its limit.
    ASSERT_GT(q[dof], hand.q_lower()[dof] + 0.1);
    ASSERT_LT(q[dof], hand.q_upper()[dof] - 0.1);
    // Touching within the tolerance: a step that ends inside the ball is rejected, but the
    // sample measure may drop slightly below zero where the nearest sample changes.
    const double d = MovedLinksDistance(object, hand, X_OH, q, dof);
    EXPECT_LE(d, options.close_tolerance_m);
    EXPECT_GE(d, -options.close_tolerance_m);
    // The first touch: a little less closed is clear of the ball, a little more digs in (the
    // joint turns links 7-14 cm long, so 0.02 rad moves their tips by about 2 mm).
    Eigen::VectorXd back = q, further = q;
    back[dof] -= 0.01;
    further[dof] += 0.02;
    EXPECT_GT(MovedLinksDistance(object, hand, X_OH, back, dof), 0.0);
    EXPECT_LT(MovedLinksDistance(object, hand, X_OH, further, dof), -options.close_tolerance_m);
  }
}

// A thin wall stops the fingers: a 1 mm plate stands between the thumb and the two fingers
// (parallel to the palm normal, facing the thumb), so every finger closing towards the others
// sweeps into it. Steps may go past the conservative bound; one that ends inside the plate is
// rejected and brackets the touch, so each finger stops on its own side of the plate, touching
// it, with no link deeper than the tolerance.
TEST(CloseFingers, FingersStopOnAThinWallInsteadOfPassingThrough) {
  const kinematics::HandModel& hand = Barrett8();
  kinematics::HandData data(hand);
  Eigen::VectorXd open = hand.q_reference();
  for (const kinematics::Finger& f : hand.fingers()) {
    for (std::size_t k = 0; k < f.flex_joints.size(); ++k) {
      const int j = f.flex_joints[k];
      const int dof = hand.joint_dof()[j];
      const int dir = hand.joint_multiplier()[j] > 0 ? f.closing_signs[k] : -f.closing_signs[k];
      open[dof] = dir > 0 ? hand.q_lower()[dof] : hand.q_upper()[dof];
    }
  }
  kinematics::ForwardKinematics(hand, open, &data, kinematics::FkLevel::kPoses);
  auto pad = [&](kinematics::PadId id) { return data.pads[static_cast<int>(id)]; };
  const Eigen::Vector3d palm_n = pad(kinematics::PadId::kPalm).nhat_HP;
  const Eigen::Vector3d thumb = pad(kinematics::PadId::kF3Tip).p_HP;
  const Eigen::Vector3d others =
      0.5 * (pad(kinematics::PadId::kF1Tip).p_HP + pad(kinematics::PadId::kF2Tip).p_HP);
  Eigen::Vector3d n = thumb - others;
  n -= n.dot(palm_n) * palm_n;
  n.normalize();
  // Halfway between the thumb's open links and the knuckles of the other two (which stand out
  // 12 mm past the pads' midpoint towards the thumb).
  const Eigen::Vector3d centre = 0.5 * (thumb + others) + 0.024 * n;
  meshes::Primitive plate{meshes::Box{Eigen::Vector3d(0.4, 0.4, 0.001)},
                          Eigen::Isometry3d::Identity()};
  plate.X_OP.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).matrix();
  plate.X_OP.translation() = centre;
  const meshes::ObjectModel object = meshes::ObjectModel::FromPrimitive(plate, "plate");
  const Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  const RealizeOptions options;
  const Eigen::VectorXd q = CloseFingers(object, hand, nullptr, X_OH, open, options, &data);
  kinematics::ForwardKinematics(hand, q, &data, kinematics::FkLevel::kPoses);
  const kinematics::HandObjectOptions exact;
  for (int fi = 0; fi < static_cast<int>(hand.fingers().size()); ++fi) {
    const kinematics::Finger& f = hand.fingers()[fi];
    SCOPED_TRACE("finger " + f.name);
    const bool is_thumb = f.tip_pad == static_cast<int>(kinematics::PadId::kF3Tip);
    double nearest = std::numeric_limits<double>::infinity();
    for (int l = 0; l < hand.num_links(); ++l) {
      if (hand.link(l).finger != fi || hand.link(l).hull.empty()) continue;
      const double d = kinematics::LinkObjectDistance(hand, data, X_OH, object, l, exact).distance;
      EXPECT_GE(d, -options.close_tolerance_m);
      nearest = std::min(nearest, d);
      // Every point of the link on the side its finger started on.
      const kinematics::LinkHull& hull = hand.link(l).hull;
      const double side = is_thumb ? 1.0 : -1.0;
      for (int v = 0; v < hull.vertices.cols(); ++v) {
        const Eigen::Vector3d p = data.X_HL[l] * hull.vertices.col(v);
        EXPECT_GT(side * n.dot(p - centre), 0.0005 - options.close_tolerance_m);
      }
    }
    EXPECT_LE(nearest, options.close_tolerance_m);  // it closed onto the plate
  }
}

// Checks shared by grasps realised by closing: every contact on the surface (the acceptance
// band) with the inward normal, at least two fingers touching (on a thin cylinder a finger may
// close onto another finger instead, where the closing stops it), J > 0, and no penetration of
// the object or between links beyond acceptance.
void ExpectWrapped(const meshes::ObjectModel& object, const PlanRequest& request,
                   const PlannedGrasp& g) {
  std::set<std::string> fingers;
  for (const GraspContact& c : g.contacts) {
    const meshes::SignedDistanceResult s = object.SignedDistance(c.p_OC);
    EXPECT_LE(std::abs(s.distance), request.acceptance.max_surface_distance_m) << c.link;
    EXPECT_GT(c.nhat_OC.dot(-s.gradient.normalized()), 0.99) << c.link;
    if (c.pad != kinematics::PadId::kPalm) fingers.insert(c.finger);
  }
  EXPECT_GE(fingers.size(), 2u);
  EXPECT_GT(g.quality.J, 0.0);
  EXPECT_LE(g.max_penetration_m, request.acceptance.max_penetration_m);
  EXPECT_LE(g.max_self_penetration_m, request.acceptance.max_penetration_m);
}

TEST(CloseFingers, PalmSupportedPinchWrapsSmallRoundObjects) {
  const kinematics::HandModel& hand = Barrett8();
  for (const char* spec :
       {"sphere:0.03", "sphere:0.06", "cylinder:0.025,0.1", "cylinder:0.04,0.12"}) {
    const meshes::ObjectModel object = meshes::LoadObject(spec);
    const PlanRequest request =
        MakePlanRequest(object, hand, {taxonomy::GraspType::kPalmSupportedPinch});
    for (const PlannerKind planner : {PlannerKind::kOptimize, PlannerKind::kRandom}) {
      SCOPED_TRACE(std::string(spec) + ", " + std::string(PlannerKindName(planner)));
      PlannerOptions options;
      options.planner = planner;
      const PlanResult r = Plan(request, options);
      ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
      const PlannedGrasp& g = *r.grasp;
      EXPECT_EQ(g.type, taxonomy::GraspType::kPalmSupportedPinch);
      ASSERT_FALSE(g.contacts.empty());
      EXPECT_EQ(g.contacts[0].pad, kinematics::PadId::kPalm);
      EXPECT_TRUE(g.contacts[0].planned);
      ExpectWrapped(object, request, g);
    }
  }
}

// The KG-3 (three joints, one per finger; each tip coupled with multiplier 0) has no more freedom
// with its wrist than three pad positions take, so it is realised by closing for every grasp type;
// the bundled hands with a spread joint or more flex joints are not (bh282 and bh280: four dofs,
// the distal joints coupled to the proximal ones). The KG-3 then plans a 4 cm ball and a 5 cm
// cube, where every inverse-kinematics realisation was rejected (a pad off its contact or a link
// inside the object),
// with both planners: every contact lies on the surface with its inward normal, at least two
// fingers touch, and nothing penetrates beyond acceptance.
TEST(CloseFingers, HandsWhoseFingersOnlyWrapAreRealisedByClosing) {
  const kinematics::HandModel kg3 = kinematics::LoadHand("kg3");
  EXPECT_TRUE(FingersOnlyWrap(kg3));
  for (const char* name : {"barrett8", "bh282", "bh280", "sdh"}) {
    EXPECT_FALSE(FingersOnlyWrap(kinematics::LoadHand(name))) << name;
  }
  for (const char* spec : {"sphere:0.04", "box:0.05,0.05,0.05"}) {
    const meshes::ObjectModel object = meshes::LoadObject(spec);
    const PlanRequest request = MakePlanRequest(object, kg3);
    for (const PlannerKind planner : {PlannerKind::kOptimize, PlannerKind::kRandom}) {
      SCOPED_TRACE(std::string(spec) + ", " + std::string(PlannerKindName(planner)));
      PlannerOptions options;
      options.planner = planner;
      const PlanResult r = Plan(request, options);
      ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
      const PlannedGrasp& g = *r.grasp;
      for (const GraspContact& c : g.contacts) {
        EXPECT_EQ(c.planned, c.pad == kinematics::PadId::kPalm) << c.link;
      }
      ExpectWrapped(object, request, g);
      testing::ExpectEveryTouchingLinkHoldsAContact(object, kg3, g,
                                                    request.acceptance.max_surface_distance_m);
    }
  }
}

}  // namespace
}  // namespace trigrasp::planning

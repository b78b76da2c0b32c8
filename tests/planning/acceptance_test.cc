// The acceptance check both planners apply (planning/acceptance.h), on grasps the random planner
// accepted and on the same grasps moved to violate one requirement at a time.

#include "planning/acceptance.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/plan_request.h"
#include "planning/random_planner.h"
#include "tests/planning/planning_test_util.h"

namespace trigrasp::planning {
namespace {

int LinkIndex(const kinematics::HandModel& hand, const std::string& name) {
  for (int i = 0; i < hand.num_links(); ++i) {
    if (hand.link(i).name == name) return i;
  }
  return -1;
}

int DofIndex(const kinematics::HandModel& hand, const std::string& name) {
  const std::vector<std::string>& d = hand.dof_names();
  return static_cast<int>(std::find(d.begin(), d.end(), name) - d.begin());
}

class AcceptanceTest : public ::testing::Test {
 protected:
  const kinematics::HandModel* hand_ = &testing::Barrett8();
  const kinematics::SelfCollisionChecker self_ = MakeAcceptanceSelfChecker(*hand_);
};

// A surface point whose signed-distance gradient is zero (a zero-area triangle: no face normal,
// no pseudo-normal) touching a pad's link has no inward normal: it gets no contact, and no zero
// normal reaches the grasp. The same link on a real face gets its contact with the face normal.
TEST_F(AcceptanceTest, TouchingPointWithoutNormalGetsNoContact) {
  kinematics::HandData data(*hand_);
  PlannedGrasp grasp;
  grasp.q = Eigen::VectorXd::Zero(hand_->num_dofs());
  kinematics::ForwardKinematics(*hand_, grasp.q, &data, kinematics::FkLevel::kPoses);
  const int link = hand_->pad(kinematics::PadId{0}).link;
  const kinematics::LinkHull& hull = hand_->link(link).hull;
  // The hull vertex farthest along the link's x: a point on the link's surface, frame O = H.
  Eigen::Index far = 0;
  hull.vertices.row(0).maxCoeff(&far);
  const Eigen::Vector3d p_O = data.X_HL[link] * hull.vertices.col(far);
  // A small box 1 m away (a valid frame) plus triangle (p_O, p_O + a, p_O + b).
  auto object_with = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    meshes::TriangleMesh mesh = meshes::LoadObject("box:0.02,0.02,0.02").mesh();
    mesh.vertices.array().colwise() += Eigen::Array3d(0, 0, 1.0);
    const int nv = mesh.num_vertices(), nt = mesh.num_triangles();
    mesh.vertices.conservativeResize(3, nv + 3);
    mesh.vertices.col(nv) = p_O;
    mesh.vertices.col(nv + 1) = p_O + a;
    mesh.vertices.col(nv + 2) = p_O + b;
    mesh.triangles.conservativeResize(3, nt + 1);
    mesh.triangles.col(nt) = Eigen::Vector3i(nv, nv + 1, nv + 2);
    return meshes::ObjectModel::FromMesh(mesh, "box and a triangle");
  };
  const meshes::ObjectModel point = object_with(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  ASSERT_EQ(point.SignedDistance(p_O).gradient, Eigen::Vector3d::Zero());
  AddTouchingContacts(point, *hand_, AcceptanceOptions{}, &grasp, &data);
  EXPECT_TRUE(grasp.contacts.empty());
  for (const GraspContact& c : grasp.contacts) EXPECT_NEAR(c.nhat_OC.norm(), 1.0, 1e-12) << c.link;
  grasp.contacts.clear();

  // A 1 mm triangle in the plane z = p_O.z: the link touches it, with normal -+z.
  const meshes::ObjectModel face =
      object_with(Eigen::Vector3d(1e-3, 0, 0), Eigen::Vector3d(0, 1e-3, 0));
  AddTouchingContacts(face, *hand_, AcceptanceOptions{}, &grasp, &data);
  ASSERT_FALSE(grasp.contacts.empty());
  for (const GraspContact& c : grasp.contacts) {
    EXPECT_NEAR(std::abs(c.nhat_OC.z()), 1.0, 1e-12) << c.link;
    EXPECT_FALSE(c.planned);
  }
}

// The search loops' bounded penetration (exact_penetration = false) against the exact check on
// the same grasps pushed 0..6 mm into the object: the same verdict every time, the same
// penetration whenever it exceeds the limit, and never more than the exact value below it.
TEST_F(AcceptanceTest, BoundedPenetrationKeepsTheVerdictAndTheExcess) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  const PlanResult r = PlanRandom(MakePlanRequest(object, *hand_));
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
      const AcceptanceReport e = CheckAcceptance(object, *hand_, self_, g, exact, &data);
      const AcceptanceReport b = CheckAcceptance(object, *hand_, self_, g, bounded, &data);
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

// The search loops' early stop (stop_at_first_failure) against the full check, on an accepted
// grasp moved along each contact normal (into the object and away from it) and turned about the
// object's axis, with and without a table just below the object: the same verdict and reason every
// time, and the same measures whenever the grasp is accepted (then every check runs).
TEST_F(AcceptanceTest, StopAtFirstFailureKeepsTheVerdictAndTheReason) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  const PlanResult r = PlanRandom(MakePlanRequest(object, *hand_));
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
  kinematics::HandData data(*hand_);
  int rejected = 0, accepted = 0;
  for (const bool table : {false, true}) {
    AcceptanceOptions full;
    full.table = table;
    full.z_table = -0.061;  // 1 mm below the cylinder's bottom face
    AcceptanceOptions early = full;
    early.stop_at_first_failure = true;
    for (int k = -8; k <= 8; ++k) {
      for (size_t c = 0; c < r.grasp->contacts.size(); ++c) {
        PlannedGrasp g = *r.grasp;
        g.X_OH.translation() += 0.001 * k * g.contacts[c].nhat_OC;
        g.X_OH.prerotate(
            Eigen::AngleAxisd(0.05 * k * static_cast<double>(c), Eigen::Vector3d::UnitX()));
        const AcceptanceReport a = CheckAcceptance(object, *hand_, self_, g, full, &data);
        const AcceptanceReport b = CheckAcceptance(object, *hand_, self_, g, early, &data);
        EXPECT_EQ(a.accepted, b.accepted) << k << " " << c;
        EXPECT_EQ(a.reason, b.reason) << k << " " << c;
        if (a.accepted) {
          EXPECT_EQ(a.max_penetration_m, b.max_penetration_m);
          EXPECT_EQ(a.min_table_clearance_m, b.min_table_clearance_m);
        }
        (a.accepted ? accepted : rejected)++;
      }
    }
  }
  EXPECT_GT(rejected, 0);
  EXPECT_GT(accepted, 0);
}

// The acceptance check rejects each violated requirement of an accepted grasp on its own.
TEST_F(AcceptanceTest, AcceptanceRejectsEachViolation) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  const PlanResult r = PlanRandom(MakePlanRequest(object, *hand_));
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
  kinematics::HandData data(*hand_);
  AcceptanceOptions ao;
  const AcceptanceReport ok = CheckAcceptance(object, *hand_, self_, *r.grasp, ao, &data);
  EXPECT_TRUE(ok.accepted) << ok.reason;
  EXPECT_TRUE(ok.self_collision_ok);
  EXPECT_LE(ok.max_self_penetration_m, ao.max_penetration_m);
  // The whole hand moved 5 mm away from the object along the first contact's normal: that
  // contact's link no longer touches it (5 mm > 1 mm).
  PlannedGrasp away = *r.grasp;
  away.X_OH.translation() -= 0.005 * away.contacts[0].nhat_OC;
  const AcceptanceReport ra = CheckAcceptance(object, *hand_, self_, away, ao, &data);
  EXPECT_FALSE(ra.reach_ok);
  EXPECT_GT(ra.max_reach_error_m, 1e-3);
  EXPECT_FALSE(ra.accepted);
  // Pushed 5 mm into the object: the contacting link penetrates (>= ~5 mm - tolerance > 1 mm).
  PlannedGrasp into = *r.grasp;
  into.X_OH.translation() += 0.005 * into.contacts[0].nhat_OC;
  const AcceptanceReport ri = CheckAcceptance(object, *hand_, self_, into, ao, &data);
  EXPECT_FALSE(ri.penetration_ok);
  EXPECT_GT(ri.max_penetration_m, 1e-3);
  // A joint beyond its upper limit.
  PlannedGrasp limits = *r.grasp;
  limits.q[0] = hand_->q_upper()[0] + 0.1;
  EXPECT_FALSE(CheckAcceptance(object, *hand_, self_, limits, ao, &data).limits_ok);
  // Not force closure.
  PlannedGrasp weak = *r.grasp;
  weak.quality.force_closure = false;
  weak.quality.J = -0.5;
  const AcceptanceReport rw = CheckAcceptance(object, *hand_, self_, weak, ao, &data);
  EXPECT_FALSE(rw.accepted);
  EXPECT_EQ(rw.reason, "the contacts are not force closure");
  // A table plane 0.5 m above the object's top: every link is below it.
  AcceptanceOptions table = ao;
  table.table = true;
  table.z_table = object.bounds().max().z() + 0.5;
  EXPECT_FALSE(CheckAcceptance(object, *hand_, self_, *r.grasp, table, &data).table_ok);
}

// F1 and F2 spread to face each other (spread pi/2) and closed on their proximal joints until their
// distal hulls overlap by 2-4 mm (found by BruteForceDepth along the FK, not by the checker):
// acceptance rejects the pose for self-collision with the depth BruteForceDepth measures. The same
// hand opened 0.3 rad passes the check, and an accepted grasp reports no overlap beyond the limit.
TEST_F(AcceptanceTest, FingersDrivenIntoEachOtherAreRejectedWithTheirDepth) {
  const kinematics::HandModel& hand = *hand_;
  const int d1 = LinkIndex(hand, "bh_finger_13_link"), d2 = LinkIndex(hand, "bh_finger_23_link");
  ASSERT_GE(d1, 0);
  ASSERT_GE(d2, 0);
  Eigen::VectorXd q = hand.q_reference();
  q[DofIndex(hand, "bh_j11_joint")] = M_PI / 2;
  q[DofIndex(hand, "bh_j21_joint")] = M_PI / 2;
  q[DofIndex(hand, "bh_j13_joint")] = 0.6;
  q[DofIndex(hand, "bh_j23_joint")] = 0.6;
  kinematics::HandData data(hand);
  auto depth_at = [&](double proximal) {
    q[DofIndex(hand, "bh_j12_joint")] = proximal;
    q[DofIndex(hand, "bh_j22_joint")] = proximal;
    kinematics::ForwardKinematics(hand, q, &data, kinematics::FkLevel::kPoses);
    const Eigen::Matrix3Xd va = data.X_HL[d1] * hand.link(d1).hull.vertices;
    const Eigen::Matrix3Xd vb = data.X_HL[d2] * hand.link(d2).hull.vertices;
    return testing::BruteForceDepth(va, vb);
  };
  double proximal = 0.3, depth = depth_at(proximal);
  ASSERT_LT(depth, 0) << "the fingers already overlap when open";
  const double upper = hand.q_upper()[DofIndex(hand, "bh_j12_joint")];
  // 50 mrad steps to the first overlap, then 5 mrad steps (each deepens it by well under 2 mm).
  while (depth < 0 && proximal < upper) depth = depth_at(proximal += 0.05);
  proximal -= 0.05;
  depth = depth_at(proximal);
  while (depth < 2e-3 && proximal < upper) depth = depth_at(proximal += 0.005);
  ASSERT_GE(depth, 2e-3) << "the distal links never overlap";
  ASSERT_LE(depth, 4e-3);

  PlannedGrasp g;  // far from the object, force closure claimed: only self-collision can fail
  g.q = q;
  g.X_OH.translation() = Eigen::Vector3d(0, 0, 1.0);
  g.quality.force_closure = true;
  g.quality.J = 1;
  const meshes::ObjectModel object = meshes::LoadObject("sphere:0.03");
  const AcceptanceReport r = CheckAcceptance(object, hand, self_, g, AcceptanceOptions{}, &data);
  EXPECT_FALSE(r.accepted);
  EXPECT_FALSE(r.self_collision_ok);
  EXPECT_TRUE(r.penetration_ok && r.reach_ok && r.limits_ok);
  // EPA stops within FCL's tolerance (1e-6) of the true depth; the deepest pair is the distal
  // pair (the proximal links are farther apart).
  std::printf("proximal %.3f rad: overlap %.6f mm (checker), %.6f mm (brute force)\n", proximal,
              r.max_self_penetration_m * 1e3, depth * 1e3);
  EXPECT_NEAR(r.max_self_penetration_m, depth, 1e-6);
  // The planner tests' independent check (every finger-finger and finger-palm pair) sees it too.
  EXPECT_NEAR(testing::DeepestSelfOverlap(hand, q), depth, 1e-6);
  EXPECT_NE(r.reason.find("bh_finger_13_link and bh_finger_23_link overlap by"), std::string::npos)
      << r.reason;
  AcceptanceOptions early;
  early.stop_at_first_failure = true;
  EXPECT_EQ(CheckAcceptance(object, hand, self_, g, early, &data).reason, r.reason);

  g.q[DofIndex(hand, "bh_j12_joint")] -= 0.3;
  g.q[DofIndex(hand, "bh_j22_joint")] -= 0.3;
  const AcceptanceReport open = CheckAcceptance(object, hand, self_, g, AcceptanceOptions{}, &data);
  EXPECT_TRUE(open.accepted) << open.reason;
  EXPECT_EQ(open.max_self_penetration_m, 0);
}

// Objects within a few tolerances across cannot be judged; 5 mm (the floor at the default 1 mm
// tolerances) and above can.
TEST_F(AcceptanceTest, ObjectWithinTheTolerancesIsTooSmall) {
  AcceptanceOptions ao;
  std::string why;
  EXPECT_TRUE(TooSmallForAcceptance(meshes::LoadObject("sphere:0.0005"), ao, &why));
  EXPECT_NE(why.find("mm across"), std::string::npos) << why;
  EXPECT_TRUE(TooSmallForAcceptance(meshes::LoadObject("sphere:0.00249"), ao, nullptr));
  EXPECT_FALSE(TooSmallForAcceptance(meshes::LoadObject("sphere:0.0025"), ao, nullptr));
  ao.max_reach_error_m = 1e-4;
  ao.max_penetration_m = 1e-4;  // tighter tolerances: a 1 mm ball is judged
  EXPECT_FALSE(TooSmallForAcceptance(meshes::LoadObject("sphere:0.0005"), ao, nullptr));
}

}  // namespace
}  // namespace trigrasp::planning

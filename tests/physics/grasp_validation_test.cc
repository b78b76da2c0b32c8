// Physics replay (MuJoCo 2.2.2): a three-finger spherical grasp holds, one-sided grasps drop,
// initial penetration is measured like an independent convex-hull computation; the push ladder
// agrees with direct replays.

#include "physics/grasp_validation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "physics/physics_object.h"
#include "physics/push_ladder.h"
#include "tests/physics/sphere_grasp.h"

namespace trigrasp::physics {
namespace {

using testing::MakeSphereGrasp;
using testing::SphereGrasp;

constexpr double kRadius = 0.04;
// F1/F2 spread of 60 degrees: with the thumb opposite, the three fingertips sit roughly 120
// degrees apart around the sphere.
constexpr double kSpread = M_PI / 3;
// Sphere centre: 12 cm above the palm frame (2 cm above the 6 cm palm top, so only fingers
// touch), and at y = 0.025 / tan(spread), where the F1 and F2 closing planes (through their
// spread axes at x = -+0.025 m, turned by the spread) cross the thumb's plane x = 0, so every
// finger closes straight towards the centre.
const Eigen::Vector3d kCenter(0, 0.025 / std::tan(kSpread), 0.12);
// Distal / proximal ratio while closing (barrett8 has independent distal joints).
constexpr double kDistalRatio = 0.5;

class GraspValidationTest : public ::testing::Test {
 protected:
  GraspValidationTest()
      : hand_(kinematics::LoadHand("barrett8")),
        sphere_(LoadPhysicsObject("sphere:" + std::to_string(kRadius))) {}
  kinematics::HandModel hand_;
  PhysicsObject sphere_;
};

TEST_F(GraspValidationTest, SphereIsAnExactPrimitiveWithSolidInertia) {
  ASSERT_EQ(sphere_.shapes.size(), 1u);
  EXPECT_EQ(sphere_.shapes[0].kind, ObjectShape::Kind::kSphere);
  EXPECT_DOUBLE_EQ(sphere_.shapes[0].size.x(), kRadius);
  // Solid sphere: I = 2/5 m r^2 per axis. The inertia comes from the 64-segment tessellation's
  // volume integrals, which underestimate r^5 / r^3 by O((pi/64)^2) ~ 0.5 %: tolerance 2 %.
  const double expected = 0.4 * kRadius * kRadius;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(sphere_.inertia_per_kg(k, k), expected, 0.02 * expected);
  }
  EXPECT_LT(sphere_.com_O.norm(), 1e-9);
}

TEST_F(GraspValidationTest, ThreeFingerSphericalGraspHolds) {
  const SphereGrasp g = MakeSphereGrasp(hand_, kRadius, kCenter, kSpread, {0, 1, 2}, kDistalRatio);
  // Every finger touches with its distal link (a fingertip grasp), to the bisection's 1e-9 m.
  for (int f = 0; f < 3; ++f) {
    EXPECT_LT(g.gap_m[f], 1e-9);
    EXPECT_EQ(g.touching_link[f], hand_.fingers()[f].links.back()) << "finger " << f;
  }
  ValidationOptions options;
  options.sliding_friction = 1.0;  // the high-friction case: a three-finger grip holds
  const ValidationResult r = ValidateGrasp(hand_, sphere_, g.X_OH, g.joint_values, options);
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  // The fingers were closed until their hull samples (6 mm apart) touch: the true hull can dip
  // between samples by about (6 mm / sqrt 2)^2 / (2 r) = 0.2 mm at r = 4 cm.
  EXPECT_LT(r.initial_penetration_m, 0.0005);
  EXPECT_TRUE(r.held) << "failed in " << PhaseName(r.failed_phase);
  ASSERT_EQ(r.phases.size(), 7u);  // settle + six pushes
  for (const PhaseResult& p : r.phases) {
    EXPECT_TRUE(p.held) << PhaseName(p.phase);
    EXPECT_LT(p.max_displacement_m, options.max_displacement) << PhaseName(p.phase);
    EXPECT_LT(p.max_rotation_rad, options.max_rotation) << PhaseName(p.phase);
    EXPECT_GE(p.final_contacts, 3) << PhaseName(p.phase);
  }
  // 0.3 s close + 0.5 s settle + 6 x 2 s pushes, to one 2 ms step.
  EXPECT_NEAR(r.simulated_time_s, 12.8, 0.0021);
}

TEST_F(GraspValidationTest, OneFingerDrops) {
  const SphereGrasp g = MakeSphereGrasp(hand_, kRadius, kCenter, kSpread, {2}, kDistalRatio);
  const ValidationResult r = ValidateGrasp(hand_, sphere_, g.X_OH, g.joint_values);
  EXPECT_FALSE(r.held);
  EXPECT_NE(r.failed_phase, Phase::kInitialPenetration);
  EXPECT_LT(r.initial_penetration_m, 0.0005);  // as above: hull sampling
  ASSERT_FALSE(r.phases.empty());
  const PhaseResult& last = r.phases.back();
  EXPECT_EQ(last.phase, r.failed_phase);
  EXPECT_FALSE(last.held);
  EXPECT_TRUE(last.max_displacement_m >= 0.02 || last.max_rotation_rad >= 15 * M_PI / 180);
}

TEST_F(GraspValidationTest, TwoFingertipsOnTheSameSideDrop) {
  // Spread 0: F1 and F2 side by side, both pressing the sphere from the same side; thumb open.
  const SphereGrasp g = MakeSphereGrasp(hand_, kRadius, kCenter, 0.0, {0, 1}, kDistalRatio);
  const ValidationResult r = ValidateGrasp(hand_, sphere_, g.X_OH, g.joint_values);
  EXPECT_FALSE(r.held);
  EXPECT_NE(r.failed_phase, Phase::kInitialPenetration);
  ASSERT_FALSE(r.phases.empty());
  EXPECT_FALSE(r.phases.back().held);
}

// Depth of a sphere (centre c, radius r) in a convex hull given by triangles: r minus the signed
// distance from c to the hull (exact point-triangle distances outside, face planes inside).
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection 5.1.5: closest point by Voronoi regions.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * vb * denom + ac * vc * denom)).norm();
}

TEST_F(GraspValidationTest, InitialPenetrationMatchesConvexHullGeometry) {
  // A 3 cm sphere sunk 1.5 cm into the palm, fingers open: deeper than 1 cm, so it fails before
  // any simulation, and the reported depth is MuJoCo's sphere-hull penetration.
  const double r = 0.03, height = 0.06 + r - 0.015;
  const PhysicsObject ball = LoadPhysicsObject("sphere:" + std::to_string(r));
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.translation() = Eigen::Vector3d(0, 0, -height);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(hand_.num_dofs());
  const ValidationResult res = ValidateGrasp(hand_, ball, X_OH, hand_.JointValues(q));
  EXPECT_FALSE(res.held);
  EXPECT_EQ(res.failed_phase, Phase::kInitialPenetration);
  EXPECT_TRUE(res.phases.empty());

  // Independent depth: every link hull posed by the kinematics library's FK.
  kinematics::HandData data(hand_);
  kinematics::ForwardKinematics(hand_, q, &data, kinematics::FkLevel::kPoses);
  const Eigen::Vector3d c_H(0, 0, height);
  double deepest = 0;
  for (int i = 0; i < hand_.num_links(); ++i) {
    const kinematics::LinkHull& hull = hand_.link(i).hull;
    if (hull.empty()) continue;
    const Eigen::Vector3d c_L = data.X_HL[i].inverse() * c_H;
    double plane_max = -1e9;
    for (int f = 0; f < hull.planes.cols(); ++f) {
      plane_max = std::max(plane_max, hull.planes.col(f).head<3>().dot(c_L) + hull.planes(3, f));
    }
    double signed_distance = plane_max;  // inside: distance to the nearest face plane (negative)
    if (plane_max > 0) {
      signed_distance = 1e9;
      for (int t = 0; t < hull.triangles.cols(); ++t) {
        signed_distance = std::min(
            signed_distance, PointTriangleDistance(c_L, hull.vertices.col(hull.triangles(0, t)),
                                                   hull.vertices.col(hull.triangles(1, t)),
                                                   hull.vertices.col(hull.triangles(2, t))));
      }
    }
    deepest = std::max(deepest, r - signed_distance);
  }
  EXPECT_GT(deepest, 0.015 - 1e-6);  // at least the palm's flat top at z = 6 cm
  // MuJoCo finds mesh contacts with libccd's MPR, whose depth is exact for a sphere against a
  // face and approximate near edges; 1 mm covers that here.
  EXPECT_NEAR(res.initial_penetration_m, deepest, 1e-3);
}

TEST_F(GraspValidationTest, RejectsBadInputNamingTheField) {
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(hand_.num_dofs());
  Eigen::VectorXd joints = hand_.JointValues(q);
  ValidationOptions bad;
  bad.timestep = -1;
  try {
    ValidateGrasp(hand_, sphere_, Eigen::Isometry3d::Identity(), joints, bad);
    FAIL() << "negative timestep accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("timestep"), std::string::npos) << e.what();
  }
  joints(0) = hand_.joint_upper()(0) + 0.1;
  try {
    ValidateGrasp(hand_, sphere_, Eigen::Isometry3d::Identity(), joints);
    FAIL() << "joint beyond its limit accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(hand_.joint_names()[0]), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      ValidateGrasp(hand_, sphere_, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(2)),
      std::invalid_argument);
}

TEST_F(GraspValidationTest, CoupledHandGetsEqualityConstraints) {
  // bh282: mimic joints follow their masters -> one <joint> equality per mimic joint, one
  // actuator per independent dof.
  const kinematics::HandModel bh282 = kinematics::LoadHand("bh282");
  const std::string xml = BuildMjcf(bh282, sphere_, Eigen::Isometry3d::Identity(), {});
  int equalities = 0, actuators = 0;
  for (size_t pos = 0; (pos = xml.find("<joint joint1=", pos)) != std::string::npos; ++pos) {
    ++equalities;
  }
  for (size_t pos = 0; (pos = xml.find("<position ", pos)) != std::string::npos; ++pos) {
    ++actuators;
  }
  EXPECT_EQ(actuators, bh282.num_dofs());
  EXPECT_EQ(equalities, bh282.num_joints() - bh282.num_dofs());
  // barrett8: every joint independent.
  const std::string xml8 = BuildMjcf(hand_, sphere_, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(xml8.find("<equality>"), std::string::npos);
}

bool HoldsAt(const kinematics::HandModel& hand, const PhysicsObject& object, const SphereGrasp& g,
             ValidationOptions options, double level_g) {
  options.push_acceleration = level_g * 9.81;
  return ValidateGrasp(hand, object, g.X_OH, g.joint_values, options).held;
}

// The push ladder (physics/push_ladder.h) against direct replays: the level it reports is held in
// a replay of its own and the next level up is dropped, the protocol's verdict is ValidateGrasp's,
// and the bisection needs at most 4 replays (2 for a grasp the protocol drops).
TEST_F(GraspValidationTest, PushLadderLevelIsHeldAndTheNextOneIsNot) {
  const kinematics::HandModel& hand = hand_;
  const PhysicsObject& sphere = sphere_;
  const std::vector<double>& levels = PushLadderLevels();
  ASSERT_TRUE(std::is_sorted(levels.begin(), levels.end()));
  ValidationOptions options;
  options.sliding_friction = 1.0;  // the three-finger grip holds at 1 g (grasp_validation_test)
  const SphereGrasp g = MakeSphereGrasp(hand, kRadius, kCenter, kSpread, {0, 1, 2}, kDistalRatio);
  const PushLadderResult r = RunPushLadder(hand, sphere, g.X_OH, g.joint_values, options);
  EXPECT_TRUE(r.held);
  EXPECT_LE(r.replays, 4);
  ASSERT_GE(r.max_push_held_g, 1.0);  // the protocol's 1 g is held, so is its level
  EXPECT_TRUE(HoldsAt(hand, sphere, g, options, r.max_push_held_g));
  const auto it = std::upper_bound(levels.begin(), levels.end(), r.max_push_held_g);
  if (it != levels.end()) {
    EXPECT_FALSE(HoldsAt(hand, sphere, g, options, *it)) << *it << " g";
  }

  // One finger: the protocol drops it; the ladder looks only below 1 g.
  const SphereGrasp one = MakeSphereGrasp(hand, kRadius, kCenter, kSpread, {2}, kDistalRatio);
  const PushLadderResult d = RunPushLadder(hand, sphere, one.X_OH, one.joint_values, options);
  const ValidationResult v = ValidateGrasp(hand, sphere, one.X_OH, one.joint_values, options);
  EXPECT_FALSE(d.held);
  EXPECT_EQ(d.failed_phase, v.failed_phase);
  EXPECT_LE(d.replays, 2);
  EXPECT_EQ(d.max_push_held_g > 0, HoldsAt(hand, sphere, one, options, levels.front()));
}

// Field-by-field equality of two replays (every number bit for bit).
void ExpectSameReplay(const ValidationResult& a, const ValidationResult& b, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.held, b.held);
  EXPECT_EQ(a.failed_phase, b.failed_phase);
  EXPECT_EQ(a.initial_penetration_m, b.initial_penetration_m);
  EXPECT_EQ(a.initial_contacts, b.initial_contacts);
  EXPECT_EQ(a.simulated_time_s, b.simulated_time_s);
  EXPECT_EQ(a.warnings, b.warnings);
  ASSERT_EQ(a.phases.size(), b.phases.size());
  for (size_t i = 0; i < a.phases.size(); ++i) {
    EXPECT_EQ(a.phases[i].phase, b.phases[i].phase);
    EXPECT_EQ(a.phases[i].held, b.phases[i].held);
    EXPECT_EQ(a.phases[i].max_displacement_m, b.phases[i].max_displacement_m);
    EXPECT_EQ(a.phases[i].max_rotation_rad, b.phases[i].max_rotation_rad);
    EXPECT_EQ(a.phases[i].final_displacement_m, b.phases[i].final_displacement_m);
    EXPECT_EQ(a.phases[i].final_contacts, b.phases[i].final_contacts);
  }
}

// GraspReplay runs the settle once and every push load from a copy of the settled state: in any
// order, each load's result is a fresh ValidateGrasp's at that load, bit for bit (MuJoCo is
// deterministic and mj_copyData copies the whole state), for a grasp that holds at some loads
// and drops at others and for one that drops before the pushes.
TEST_F(GraspValidationTest, ReplayFromOneSettleEqualsFreshReplays) {
  ValidationOptions options;
  options.sliding_friction = 1.0;
  options.push_time = 0.5;  // shorter stages keep the test fast; the copy is what is tested
  const SphereGrasp g = MakeSphereGrasp(hand_, kRadius, kCenter, kSpread, {0, 1, 2}, kDistalRatio);
  GraspReplay replay(hand_, sphere_, g.X_OH, g.joint_values, options);
  bool some_held = false, some_dropped = false;
  for (double level_g : {3.0, 0.5, 8.0, 3.0}) {
    ValidationOptions o = options;
    o.push_acceleration = level_g * 9.81;
    const ValidationResult fresh = ValidateGrasp(hand_, sphere_, g.X_OH, g.joint_values, o);
    ExpectSameReplay(replay.Push(o.push_acceleration), fresh,
                     (std::to_string(level_g) + " g").c_str());
    (fresh.held ? some_held : some_dropped) = true;
  }
  EXPECT_TRUE(some_held);
  EXPECT_TRUE(some_dropped);

  const SphereGrasp one = MakeSphereGrasp(hand_, kRadius, kCenter, kSpread, {2}, kDistalRatio);
  GraspReplay dropped(hand_, sphere_, one.X_OH, one.joint_values, options);
  ExpectSameReplay(dropped.Push(9.81),
                   ValidateGrasp(hand_, sphere_, one.X_OH, one.joint_values, options), "1 finger");
  EXPECT_THROW(dropped.Push(-1), std::invalid_argument);
}

// The rest stop against full replays: the held three-finger grip comes to rest under each push
// (the stages end early, so less time is simulated), with the same verdict and ladder level,
// and every stage's largest displacement within what creeping at rest_speed over a whole push
// could add (rest_speed x push_time = 0.2 mm); the one-finger grasp fails in the same stage.
TEST_F(GraspValidationTest, RestStopAgreesWithFullReplays) {
  ValidationOptions full;
  full.sliding_friction = 1.0;
  ValidationOptions rest = full;
  rest.rest_stop = true;
  const SphereGrasp g = MakeSphereGrasp(hand_, kRadius, kCenter, kSpread, {0, 1, 2}, kDistalRatio);
  const ValidationResult a = ValidateGrasp(hand_, sphere_, g.X_OH, g.joint_values, full);
  const ValidationResult b = ValidateGrasp(hand_, sphere_, g.X_OH, g.joint_values, rest);
  ASSERT_TRUE(a.held);
  EXPECT_TRUE(b.held);
  ASSERT_EQ(b.phases.size(), a.phases.size());
  EXPECT_LT(b.simulated_time_s, a.simulated_time_s - 1.0);
  const double creep = rest.rest_speed * rest.push_time;
  for (size_t i = 0; i < a.phases.size(); ++i) {
    EXPECT_NEAR(b.phases[i].max_displacement_m, a.phases[i].max_displacement_m, creep)
        << PhaseName(a.phases[i].phase);
  }
  EXPECT_EQ(RunPushLadder(hand_, sphere_, g.X_OH, g.joint_values, rest).max_push_held_g,
            RunPushLadder(hand_, sphere_, g.X_OH, g.joint_values, full).max_push_held_g);

  const SphereGrasp one = MakeSphereGrasp(hand_, kRadius, kCenter, kSpread, {2}, kDistalRatio);
  const ValidationResult c = ValidateGrasp(hand_, sphere_, one.X_OH, one.joint_values, full);
  const ValidationResult d = ValidateGrasp(hand_, sphere_, one.X_OH, one.joint_values, rest);
  ASSERT_FALSE(c.held);
  EXPECT_FALSE(d.held);
  EXPECT_EQ(d.failed_phase, c.failed_phase);
}

}  // namespace
}  // namespace trigrasp::physics

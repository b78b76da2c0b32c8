#include "kinematics/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_model.h"

namespace trigrasp::kinematics {
namespace {

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

Eigen::VectorXd RandomQ(const HandModel& m, std::mt19937_64& rng) {
  Eigen::VectorXd q(m.num_dofs());
  for (int i = 0; i < q.size(); ++i) {
    q[i] = std::uniform_real_distribution<double>(m.q_lower()[i], m.q_upper()[i])(rng);
  }
  return q;
}

struct RoundTripStats {
  int trials = 0, recovered = 0, reachable_verdicts = 0;
};

// FK -> IK round trip: random q within limits, random wrist pose; the initial guess is the true
// pose perturbed by up to 1 cm / 0.1 rad and q by up to 0.1 rad (clamped). Success = every
// target pad back within 0.1 mm (the threshold).
RoundTripStats RoundTrips(const std::string& hand, const std::vector<PadId>& pads,
                          bool with_normals, int trials, unsigned seed) {
  const HandModel m = LoadHand(hand);
  HandData d(m);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  RoundTripStats stats;
  IkOptions options;
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q = RandomQ(m, rng);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = RandomRotation(rng);
    X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2;
    ForwardKinematics(m, q, &d);
    std::vector<IkTarget> targets;
    for (PadId p : pads) {
      IkTarget target;
      target.pad = p;
      target.p_O = X * d.pads[int(p)].p_HP;
      if (with_normals) target.n_O = X.linear() * d.pads[int(p)].nhat_HP;
      targets.push_back(target);
    }
    Eigen::Matrix<double, 6, 1> xi;
    xi << 0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng), 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng);
    const Eigen::Isometry3d X0 = ApplyWristTwist(X, xi / std::sqrt(3.0));
    Eigen::VectorXd q0 = q;
    for (int i = 0; i < q0.size(); ++i) q0[i] += 0.1 * u(rng);
    const IkResult r = SolveIk(m, targets, X0, q0, options, &d);
    ++stats.trials;
    // Independent check of the result by a fresh FK.
    HandData check(m);
    ForwardKinematics(m, r.q, &check);
    double worst = 0;
    for (const IkTarget& target : targets) {
      worst = std::max(worst, (r.X_OH * check.pads[int(target.pad)].p_HP - target.p_O).norm());
    }
    EXPECT_NEAR(worst, r.max_residual_m, 1e-12);
    EXPECT_TRUE(m.WithinLimits(r.q));
    if (worst < 1e-4) ++stats.recovered;
    if (r.reachable) ++stats.reachable_verdicts;
    EXPECT_EQ(r.reachable, worst <= options.reach_tolerance_m &&
                               r.max_normal_error_rad <= options.normal_tolerance_rad);
  }
  return stats;
}

// >= 99 % of round trips recover the pads to < 0.1 mm. 300 trials per case keep the
// test ~1 s; one failure in 100 is allowed by the requirement.
TEST(InverseKinematics, RoundTripBarrett8ThreeTips) {
  const auto s =
      RoundTrips("barrett8", {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip}, false, 300, 11);
  EXPECT_GE(s.recovered, 0.99 * s.trials) << s.recovered << "/" << s.trials;
}
TEST(InverseKinematics, RoundTripBarrett8ThreeTipsWithNormals) {
  const auto s =
      RoundTrips("barrett8", {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip}, true, 300, 12);
  EXPECT_GE(s.recovered, 0.99 * s.trials) << s.recovered << "/" << s.trials;
  EXPECT_GE(s.reachable_verdicts, 0.99 * s.trials);
}
TEST(InverseKinematics, RoundTripBarrett8TipsAndPalm) {
  const auto s = RoundTrips("barrett8", {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip, PadId::kPalm},
                            false, 300, 13);
  EXPECT_GE(s.recovered, 0.99 * s.trials) << s.recovered << "/" << s.trials;
}
TEST(InverseKinematics, RoundTripBarrett8TwoTips) {
  const auto s = RoundTrips("barrett8", {PadId::kF1Tip, PadId::kF3Tip}, true, 300, 14);
  EXPECT_GE(s.recovered, 0.99 * s.trials) << s.recovered << "/" << s.trials;
}
TEST(InverseKinematics, RoundTripBh282ThreeTips) {
  const auto s = RoundTrips("bh282", {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip}, false, 300, 15);
  EXPECT_GE(s.recovered, 0.99 * s.trials) << s.recovered << "/" << s.trials;
}
TEST(InverseKinematics, RoundTripBh280InnerPads) {
  const auto s =
      RoundTrips("bh280", {PadId::kF1Inner, PadId::kF2Tip, PadId::kF3Inner}, false, 300, 16);
  EXPECT_GE(s.recovered, 0.99 * s.trials) << s.recovered << "/" << s.trials;
}

// Targets farther apart than any two fingertips can be: the BH8-282's fingertip pads are at most
// ~0.30 m apart (2 x 0.1415 m at q = 0, plus the 0.025 m spread offsets), so 0.5 m is
// unreachable from any start; the verdict must say so, with the residual it got.
TEST(InverseKinematics, TargetsTooFarApartAreUnreachable) {
  for (const std::string& hand : BundledHandNames()) {
    const HandModel m = LoadHand(hand);
    HandData d(m);
    std::vector<IkTarget> targets(2);
    targets[0].pad = PadId::kF1Tip;
    targets[0].p_O = Eigen::Vector3d(-0.25, 0, 0);
    targets[1].pad = PadId::kF3Tip;
    targets[1].p_O = Eigen::Vector3d(0.25, 0, 0);
    IkOptions options;
    options.restarts = 3;
    const IkResult r = SolveIk(m, targets, Eigen::Isometry3d::Identity(),
                               Eigen::VectorXd::Zero(m.num_dofs()), options, &d);
    EXPECT_FALSE(r.reachable) << hand;
    // Each pad is at least (0.5 - 0.30) / 2 = 0.1 m short; allow some slack for the bound.
    EXPECT_GT(r.max_residual_m, 0.05) << hand;
    EXPECT_TRUE(m.WithinLimits(r.q));
  }
}

// With the wrist fixed, a single fingertip target on its own finger's workspace is solved by q.
TEST(InverseKinematics, FixedWristSolvesJointsOnly) {
  const HandModel m = LoadHand("barrett8");
  HandData d(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(8);
  q[m.JointIndex("bh_j12_joint")] = 0.8;
  q[m.JointIndex("bh_j13_joint")] = 0.4;
  ForwardKinematics(m, q, &d);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.01, 0.02, 0.03);
  IkTarget target;
  target.pad = PadId::kF1Tip;
  target.p_O = X * d.pads[0].p_HP;
  IkOptions options;
  options.solve_wrist = false;
  const IkResult r = SolveIk(m, {target}, X, Eigen::VectorXd::Constant(8, 0.2), options, &d);
  EXPECT_TRUE(r.reachable);
  EXPECT_LT(r.max_residual_m, 1e-5);
  EXPECT_TRUE(r.X_OH.isApprox(X, 1e-15));
}

TEST(InverseKinematics, RejectsBadInput) {
  const HandModel m = LoadHand("bh282");
  HandData d(m);
  IkTarget t;
  EXPECT_THROW(SolveIk(m, {}, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(4), {}, &d),
               std::invalid_argument);
  EXPECT_THROW(SolveIk(m, {t}, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(3), {}, &d),
               std::invalid_argument);
  t.n_O = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(SolveIk(m, {t}, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(4), {}, &d),
               std::invalid_argument);
  IkOptions bad;
  bad.tolerance_m = 0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("tolerance_m"), std::string::npos);
  for (double stall : {-1e-9, 1.0}) {
    IkOptions o;
    o.stall_decrease = stall;
    EXPECT_FALSE(o.IsValid(&error)) << stall;
    EXPECT_NE(error.find("stall_decrease"), std::string::npos);
  }
}

// A start that stalls stops early and ends where running every iteration ends, up to what the
// skipped iterations could still gain: three fingertip targets the pads reach (FK of a random
// pose), each with a random normal the pads cannot all face, from a perturbed start, on every
// bundled hand.
TEST(InverseKinematics, StallStopEndsWhereTheFullRunEnds) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const std::string& hand : BundledHandNames()) {
    const HandModel m = LoadHand(hand);
    HandData d(m);
    IkOptions full, stall;
    stall.stall_decrease = kIkStallDecrease;
    int fewer = 0;
    for (int t = 0; t < 20; ++t) {
      ForwardKinematics(m, RandomQ(m, rng), &d);
      std::vector<IkTarget> targets;
      for (PadId pad : {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip}) {
        IkTarget target;
        target.pad = pad;
        target.p_O = d.pads[int(pad)].p_HP;
        target.n_O = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
        targets.push_back(target);
      }
      const Eigen::VectorXd q0 = RandomQ(m, rng);
      const IkResult a = SolveIk(m, targets, Eigen::Isometry3d::Identity(), q0, full, &d);
      const IkResult b = SolveIk(m, targets, Eigen::Isometry3d::Identity(), q0, stall, &d);
      EXPECT_LE(b.iterations, a.iterations) << hand;
      if (b.iterations < a.iterations) ++fewer;
      EXPECT_EQ(a.reachable, b.reachable) << hand;
      // A relative cost gain of 1e-9 per 5 steps, over at most 60 steps, changes residuals of
      // ~1 cm by ~1e-10 m when the path goes on as it did; 1e-6 m and 1e-4 rad leave a margin.
      EXPECT_NEAR(a.max_residual_m, b.max_residual_m, 1e-6) << hand << " trial " << t;
      EXPECT_NEAR(a.max_normal_error_rad, b.max_normal_error_rad, 1e-4) << hand << " trial " << t;
    }
    EXPECT_GE(fewer, 10) << hand;  // most such starts stall well before max_iterations
  }
}

}  // namespace
}  // namespace trigrasp::kinematics

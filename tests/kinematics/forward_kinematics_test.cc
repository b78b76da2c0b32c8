#include "kinematics/forward_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kinematics/hand_model.h"

namespace trigrasp::kinematics {
namespace {

// Elementary rotations used to write the URDF chains out by hand (independent of the library's
// URDF parsing and tree walk).
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }
Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }

int Link(const HandModel& m, const char* name) {
  const int i = m.LinkIndex(name);
  EXPECT_GE(i, 0) << name;
  return i;
}

Eigen::VectorXd Dofs(const HandModel& m,
                     std::initializer_list<std::pair<const char*, double>> values) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.num_dofs());
  for (const auto& [name, v] : values) {
    const auto& names = m.dof_names();
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    q[it - names.begin()] = v;
  }
  return q;
}

// Tolerance for hand-derived poses: the URDF writes pi/2 as 1.5708 (error 3.7e-6 rad), which
// moves points 0.15 m from the axis by up to 6e-7 m; we use the URDF's own 1.5708 below, so the
// only difference is floating point (1e-12); 1e-9 leaves a margin.
constexpr double kPoseTol = 1e-9;

// bh282, q = 0. From bh282.urdf:
//   j11: origin xyz (-0.025, 0, 0.0252), rpy (0, 0, 1.5708) -> R_HK = Rz(1.5708)
//   j12: origin xyz (-0.05, 0, 0.0339) in K, rpy (1.5708, 0, 0) -> R_HP = Rz(1.5708) Rx(1.5708)
//        p_HP = (-0.025, 0, 0.0252) + Rz(90deg)(-0.05, 0, 0.0339) = (-0.025, -0.05, 0.0591)
//   j13: origin xyz (-0.069936, 0.003, 0) in P, no rotation
//        p_HD = p_HP + R_HP (-0.069936, 0.003, 0) = (-0.025, -0.119936, 0.0621)
TEST(ForwardKinematics, Bh282ZeroPoseMatchesHandComputedUrdfChain) {
  const HandModel m = LoadHand("bh282");
  HandData d(m);
  ForwardKinematics(m, Eigen::VectorXd::Zero(m.num_dofs()), &d);
  const Eigen::Matrix3d R_HP = Rz(1.5708) * Rx(1.5708);
  const Eigen::Vector3d p_HP =
      Eigen::Vector3d(-0.025, 0, 0.0252) + Rz(1.5708) * Eigen::Vector3d(-0.05, 0, 0.0339);
  const Eigen::Vector3d p_HD = p_HP + R_HP * Eigen::Vector3d(-0.069936, 0.003, 0);
  EXPECT_TRUE(p_HP.isApprox(Eigen::Vector3d(-0.025, -0.05, 0.0591), 1e-4));
  const int prox = Link(m, "bh_finger_12_link"), dist = Link(m, "bh_finger_13_link");
  EXPECT_LT((d.X_HL[prox].translation() - p_HP).norm(), kPoseTol);
  EXPECT_LT((d.X_HL[prox].linear() - R_HP).norm(), kPoseTol);
  EXPECT_LT((d.X_HL[dist].translation() - p_HD).norm(), kPoseTol);
  EXPECT_LT((d.X_HL[dist].linear() - R_HP).norm(), kPoseTol);
  // Numeric form of the derivation above (to 1e-5: 1.5708 vs pi/2).
  EXPECT_LT((p_HD - Eigen::Vector3d(-0.025, -0.119936, 0.0621)).norm(), 1e-5);
}

// bh282 with F1 proximal at pi/2 and the URDF mimic: j13 = 0.3442622950819672 * j12.
// The proximal link turns about its -z axis: R_HP = Rz(1.5708) Rx(1.5708) Rz(-th12), and
//   p_HD = p_HP + R_HP (-0.069936, 0.003, 0); with th12 = pi/2, Rz(-pi/2)(x, y, 0) = (y, -x, 0)
//   = (0.003, 0.069936, 0); Rx(90)(a, b, c) = (a, -c, b) -> (0.003, 0, 0.069936);
//   Rz(90)(a, b, c) = (-b, a, c) -> (0, 0.003, 0.069936): the finger points up (+z, closing).
//   p_HD = (-0.025, -0.047, 0.129036); R_HD = R_HP Rz(-0.3442622950819672 * pi/2).
TEST(ForwardKinematics, Bh282ProximalNinetyDegreesWithMimicDistal) {
  const HandModel m = LoadHand("bh282");
  HandData d(m);
  const double th = M_PI / 2;
  ForwardKinematics(m, Dofs(m, {{"bh_j12_joint", th}}), &d);
  const Eigen::Matrix3d R_HP = Rz(1.5708) * Rx(1.5708) * Rz(-th);
  const Eigen::Vector3d p_HP =
      Eigen::Vector3d(-0.025, 0, 0.0252) + Rz(1.5708) * Eigen::Vector3d(-0.05, 0, 0.0339);
  const Eigen::Vector3d p_HD = p_HP + R_HP * Eigen::Vector3d(-0.069936, 0.003, 0);
  const Eigen::Matrix3d R_HD = R_HP * Rz(-0.3442622950819672 * th);
  const int dist = Link(m, "bh_finger_13_link");
  EXPECT_LT((d.X_HL[dist].translation() - p_HD).norm(), kPoseTol);
  EXPECT_LT((d.X_HL[dist].linear() - R_HD).norm(), kPoseTol);
  EXPECT_LT((p_HD - Eigen::Vector3d(-0.025, -0.047, 0.129036)).norm(), 1e-5);
  // The mimic joint value is reported too.
  EXPECT_NEAR(d.joint_values[m.JointIndex("bh_j13_joint")], 0.3442622950819672 * th, 1e-15);
  EXPECT_NEAR(d.joint_values[m.JointIndex("bh_j21_joint")], 0.0, 1e-15);
}

// barrett8 spread: F1 turns about its -z axis, F2 about +z (independent in barrett8). With both
// at pi/2: R_HK1 = Rz(1.5708) Rz(-pi/2) ~ I, so F1's flexion axis sits at
// (-0.025, 0, 0.0252) + (-0.05, 0, 0.0339) = (-0.075, 0, 0.0591); R_HK2 = Rz(1.5708 + pi/2) ~
// Rz(pi), F2's at (0.025, 0, 0.0252) + Rz(pi)(-0.05, 0, 0.0339) = (0.075, 0, 0.0591): the "T" of
// SOURCES.md, F1 and F2 opposing along x.
TEST(ForwardKinematics, Barrett8SpreadNinetyDegreesGivesOpposedFingers) {
  const HandModel m = LoadHand("barrett8");
  ASSERT_EQ(m.num_dofs(), 8);
  HandData d(m);
  const double s = M_PI / 2;
  ForwardKinematics(m, Dofs(m, {{"bh_j11_joint", s}, {"bh_j21_joint", s}}), &d);
  const Eigen::Vector3d p1 =
      Eigen::Vector3d(-0.025, 0, 0.0252) + Rz(1.5708 - s) * Eigen::Vector3d(-0.05, 0, 0.0339);
  const Eigen::Vector3d p2 =
      Eigen::Vector3d(0.025, 0, 0.0252) + Rz(1.5708 + s) * Eigen::Vector3d(-0.05, 0, 0.0339);
  EXPECT_LT((d.X_HL[Link(m, "bh_finger_12_link")].translation() - p1).norm(), kPoseTol);
  EXPECT_LT((d.X_HL[Link(m, "bh_finger_22_link")].translation() - p2).norm(), kPoseTol);
  EXPECT_LT((p1 - Eigen::Vector3d(-0.075, 0, 0.0591)).norm(), 1e-5);
  EXPECT_LT((p2 - Eigen::Vector3d(0.075, 0, 0.0591)).norm(), 1e-5);
  const Eigen::Matrix3d R2 = Rz(1.5708 + s) * Rx(1.5708);
  EXPECT_LT((d.X_HL[Link(m, "bh_finger_22_link")].linear() - R2).norm(), kPoseTol);
}

// bh280, q = 0: j11 at (0.025, 0, 0.0415) rpy (0, 0, -1.5708); the flexion axis is at
// (0.025, 0, 0.0415) + Rz(-90)(-0.05, 0, 0.0339) = (0.025, 0.05, 0.0754); F3's proximal joint sits
// on the palm at (0, -0.05, 0.0754) with rpy (1.5708, 0, 1.5708) = Rz(1.5708) Ry(0) Rx(1.5708).
TEST(ForwardKinematics, Bh280ZeroPose) {
  const HandModel m = LoadHand("bh280");
  HandData d(m);
  ForwardKinematics(m, Eigen::VectorXd::Zero(m.num_dofs()), &d);
  const Eigen::Vector3d p12 =
      Eigen::Vector3d(0.025, 0, 0.0415) + Rz(-1.5708) * Eigen::Vector3d(-0.05, 0, 0.0339);
  EXPECT_LT((d.X_HL[Link(m, "bh_finger_12_link")].translation() - p12).norm(), kPoseTol);
  const int f32 = Link(m, "bh_finger_32_link");
  EXPECT_LT((d.X_HL[f32].translation() - Eigen::Vector3d(0, -0.05, 0.0754)).norm(), kPoseTol);
  EXPECT_LT((d.X_HL[f32].linear() - Rz(1.5708) * Rx(1.5708)).norm(), kPoseTol);
  // Fixed 40-degree frame after the distal link (rpy 0 0 0.698132).
  const int f14 = Link(m, "bh_finger_14_link"), f13 = Link(m, "bh_finger_13_link");
  EXPECT_LT((d.X_HL[f14].linear() - d.X_HL[f13].linear() * Rz(0.698132)).norm(), kPoseTol);
}

// SOURCES.md: at q = 0 the outermost fingertip points lie at |y| = 0.1676 m, z = 0.097 (bh282)
// and 0.1133 (bh280). Checked on the distal links' hull vertices (the hull keeps the extreme
// mesh vertices exactly); SOURCES.md rounds to 0.1 mm / 1 mm.
TEST(ForwardKinematics, FingertipExtremesMatchSourcesNote) {
  for (const auto& [name, z] :
       {std::pair<const char*, double>{"bh282", 0.097}, {"bh280", 0.1133}}) {
    const HandModel m = LoadHand(name);
    HandData d(m);
    ForwardKinematics(m, Eigen::VectorXd::Zero(m.num_dofs()), &d);
    const int dist = Link(m, "bh_finger_13_link");
    const Eigen::Matrix3Xd v = d.X_HL[dist] * m.link(dist).hull.vertices;
    Eigen::Index i;
    const double ymax = v.row(1).cwiseAbs().maxCoeff(&i);
    EXPECT_NEAR(ymax, 0.1676, 1e-4) << name;
    EXPECT_NEAR(v(2, i), z, 1e-3) << name;
  }
}

// Finite differences: central differences with h = 1e-6 have truncation error ~h^2 |f'''| / 6
// ~ 1e-13 and round-off ~1e-16 / h ~ 1e-10 for these ~0.1 m quantities, so 1e-6 is a loose bound.
void CheckJacobiansByFiniteDifferences(const std::string& name, int trials) {
  const HandModel m = LoadHand(name);
  HandData d(m), dp(m), dm(m);
  std::mt19937_64 rng(7);
  const double h = 1e-6;
  for (int t = 0; t < trials; ++t) {
    Eigen::VectorXd q(m.num_dofs());
    for (int i = 0; i < q.size(); ++i) {
      q[i] = std::uniform_real_distribution<double>(m.q_lower()[i], m.q_upper()[i])(rng);
    }
    ForwardKinematics(m, q, &d);
    for (int i = 0; i < q.size(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      ForwardKinematics(m, qp, &dp, FkLevel::kPoses);
      ForwardKinematics(m, qm, &dm, FkLevel::kPoses);
      for (int p = 0; p < kNumPads; ++p) {
        const Eigen::Vector3d fd_p = (dp.pads[p].p_HP - dm.pads[p].p_HP) / (2 * h);
        const Eigen::Vector3d fd_n = (dp.pads[p].nhat_HP - dm.pads[p].nhat_HP) / (2 * h);
        EXPECT_LT((d.pads[p].Jp_q.col(i) - fd_p).cwiseAbs().maxCoeff(), 1e-6)
            << name << " pad " << PadName(PadId(p)) << " dof " << i;
        EXPECT_LT((d.pads[p].Jn_q.col(i) - fd_n).cwiseAbs().maxCoeff(), 1e-6)
            << name << " pad " << PadName(PadId(p)) << " dof " << i;
      }
    }
    // Wrist twist and the object-frame q Jacobians.
    Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
    std::normal_distribution<double> g;
    X_OH.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().matrix();
    X_OH.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
    for (int p = 0; p < kNumPads; ++p) {
      PadInObject po;
      PadInObjectFrame(m, d, X_OH, PadId(p), &po);
      EXPECT_LT((po.Jp_q - X_OH.linear() * d.pads[p].Jp_q).norm(), 1e-12);
      for (int k = 0; k < 6; ++k) {
        Eigen::Matrix<double, 6, 1> xi = Eigen::Matrix<double, 6, 1>::Zero();
        xi[k] = h;
        const Eigen::Isometry3d Xp = ApplyWristTwist(X_OH, xi);
        const Eigen::Isometry3d Xm = ApplyWristTwist(X_OH, -xi);
        const Eigen::Vector3d fd_p = (Xp * d.pads[p].p_HP - Xm * d.pads[p].p_HP) / (2 * h);
        const Eigen::Vector3d fd_n =
            (Xp.linear() * d.pads[p].nhat_HP - Xm.linear() * d.pads[p].nhat_HP) / (2 * h);
        EXPECT_LT((po.Jp_wrist.col(k) - fd_p).cwiseAbs().maxCoeff(), 1e-6);
        EXPECT_LT((po.Jn_wrist.col(k) - fd_n).cwiseAbs().maxCoeff(), 1e-6);
      }
    }
  }
}

TEST(ForwardKinematics, PadJacobiansMatchFiniteDifferencesBarrett8) {
  CheckJacobiansByFiniteDifferences("barrett8", 20);
}
TEST(ForwardKinematics, PadJacobiansMatchFiniteDifferencesBh282) {
  CheckJacobiansByFiniteDifferences("bh282", 20);
}
TEST(ForwardKinematics, PadJacobiansMatchFiniteDifferencesBh280) {
  CheckJacobiansByFiniteDifferences("bh280", 20);
}

// PointJacobian of a pad point equals the pad Jacobian (same formula, different entry point).
TEST(ForwardKinematics, PointJacobianAgreesWithPadJacobian) {
  const HandModel m = LoadHand("barrett8");
  HandData d(m);
  Eigen::VectorXd q = 0.5 * (m.q_lower() + m.q_upper());
  ForwardKinematics(m, q, &d);
  for (int p = 0; p < kNumPads; ++p) {
    DofJacobian J;
    PointJacobian(m, d, m.pad(PadId(p)).link, d.pads[p].p_HP, &J);
    EXPECT_LT((J - d.pads[p].Jp_q).norm(), 1e-15);
  }
}

// FK at kPoses then PadJacobians runs the same arithmetic as FK at kPadJacobians: the Jacobians
// are equal bit for bit, over random configurations of every bundled three-fingered hand.
TEST(ForwardKinematics, PadJacobiansAfterPosesEqualFullLevel) {
  for (const char* name : {"barrett8", "bh282", "bh280"}) {
    const HandModel m = LoadHand(name);
    HandData full(m), split(m);
    std::mt19937_64 rng(11);
    for (int t = 0; t < 10; ++t) {
      Eigen::VectorXd q(m.num_dofs());
      for (int i = 0; i < q.size(); ++i) {
        q[i] = std::uniform_real_distribution<double>(m.q_lower()[i], m.q_upper()[i])(rng);
      }
      ForwardKinematics(m, q, &full);
      ForwardKinematics(m, q, &split, FkLevel::kPoses);
      EXPECT_FALSE(split.jacobians_valid);
      PadJacobians(m, &split);
      EXPECT_TRUE(split.jacobians_valid);
      for (int p = 0; p < kNumPads; ++p) {
        EXPECT_EQ(split.pads[p].Jp_q, full.pads[p].Jp_q) << name << " pad " << p;
        EXPECT_EQ(split.pads[p].Jn_q, full.pads[p].Jn_q) << name << " pad " << p;
      }
    }
    HandData other(LoadHand(std::string(name) == "barrett8" ? "bh282" : "barrett8"));
    EXPECT_THROW(PadJacobians(m, &other), std::invalid_argument);
    EXPECT_THROW(PadJacobians(m, nullptr), std::invalid_argument);
  }
}

TEST(ForwardKinematics, RejectsWrongSizes) {
  const HandModel m = LoadHand("bh282");
  HandData d(m);
  EXPECT_THROW(ForwardKinematics(m, Eigen::VectorXd::Zero(3), &d), std::invalid_argument);
  const HandModel m8 = LoadHand("barrett8");
  EXPECT_THROW(ForwardKinematics(m8, Eigen::VectorXd::Zero(8), &d), std::invalid_argument);
  HandData d8(m8);
  ForwardKinematics(m8, Eigen::VectorXd::Zero(8), &d8, FkLevel::kPoses);
  PadInObject po;
  EXPECT_THROW(PadInObjectFrame(m8, d8, Eigen::Isometry3d::Identity(), PadId::kF1Tip, &po),
               std::invalid_argument);
}

// ApplyWristTwist: pure translation and a rotation about the hand origin.
TEST(ForwardKinematics, WristTwistDefinition) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1, 2, 3);
  Eigen::Matrix<double, 6, 1> xi;
  xi << 0.1, 0.2, 0.3, 0, 0, M_PI / 2;
  const Eigen::Isometry3d Y = ApplyWristTwist(X, xi);
  EXPECT_LT((Y.translation() - Eigen::Vector3d(1.1, 2.2, 3.3)).norm(), 1e-15);
  EXPECT_LT((Y.linear() - Rz(M_PI / 2)).norm(), 1e-15);
}

}  // namespace
}  // namespace trigrasp::kinematics

// Friction cone value type and the contract's tangent basis / cone edges / wrench map.
#include "quality/friction_cone.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quality/grasp_wrench_space.h"

namespace trigrasp::quality {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Contract §2: e_k is the axis with the smallest |n_k|, lowest k on ties; t1 = normalize(n x e_k).
TEST(TangentBasis, FollowsContract) {
  const Eigen::Vector3d n1(0.0, 0.6, 0.8);  // smallest |n_k| at k = 0
  const TangentBasis b1 = ComputeTangentBasis(n1);
  EXPECT_EQ(b1.axis, 0);
  // n x e_x = (0, n_z, -n_y) = (0, 0.8, -0.6): already unit.
  EXPECT_LT((b1.t1 - Eigen::Vector3d(0.0, 0.8, -0.6)).norm(), 1e-15);
  EXPECT_LT((b1.t2 - n1.cross(b1.t1)).norm(), 1e-15);
  // Ties: (1,1,1)/sqrt3 uses k = 0; (1,0,0) has a tie between k = 1 and 2 and uses k = 1.
  EXPECT_EQ(ComputeTangentBasis(Eigen::Vector3d(1, 1, 1).normalized()).axis, 0);
  EXPECT_EQ(ComputeTangentBasis(Eigen::Vector3d::UnitX()).axis, 1);
  EXPECT_EQ(ComputeTangentBasis(Eigen::Vector3d(0.8, -0.6, 0.0)).axis, 2);
  // Orthonormal, right-handed frame (t1, t2, n).
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const TangentBasis b = ComputeTangentBasis(n);
    EXPECT_NEAR(b.t1.norm(), 1.0, 1e-15);
    EXPECT_NEAR(b.t2.norm(), 1.0, 1e-15);
    EXPECT_NEAR(b.t1.dot(n), 0.0, 1e-15);
    EXPECT_NEAR(b.t1.cross(b.t2).dot(n), 1.0, 1e-15);
  }
}

TEST(FrictionCone, EdgesHaveUnitNormalComponentAndLieOnTheCone) {
  const FrictionCone cone(0.5);
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, 0.9).normalized();
  const Eigen::Matrix<double, 3, 8> edges = cone.LinearizedEdges<8>(n);
  const TangentBasis b = ComputeTangentBasis(n);
  for (int j = 0; j < 8; ++j) {
    EXPECT_NEAR(edges.col(j).dot(n), 1.0, 1e-15);
    EXPECT_NEAR((edges.col(j) - n).norm(), 0.5, 1e-15);  // tangential part mu
    const double a = 2 * kPi * j / 8;
    EXPECT_NEAR(edges.col(j).dot(b.t1), 0.5 * std::cos(a), 1e-15);
    EXPECT_NEAR(edges.col(j).dot(b.t2), 0.5 * std::sin(a), 1e-15);
    EXPECT_TRUE(cone.Contains(edges.col(j), n, 1e-12));
  }
  // Edge sum = m n (the average is the normal), used by the analytic tests.
  EXPECT_LT((edges.rowwise().sum() - 8 * n).norm(), 1e-14);
}

TEST(FrictionCone, ContainsAndProject) {
  const FrictionCone cone(0.5);
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(cone.Contains(Eigen::Vector3d(0.3, 0.0, 1.0), n));
  EXPECT_FALSE(cone.Contains(Eigen::Vector3d(0.6, 0.0, 1.0), n));
  EXPECT_FALSE(cone.Contains(Eigen::Vector3d(0.0, 0.0, -1.0), n));
  // Inside: unchanged. Polar cone: zero. Else onto the boundary ray n + mu e: f = (2, 0, 1) has
  // f_n = 1, |f_t| = 2, e = x, so alpha = (f_n + mu |f_t|) / (1 + mu^2) = 2 / 1.25 = 1.6 and the
  // projection is 1.6 (0.5, 0, 1) = (0.8, 0, 1.6).
  EXPECT_LT(
      (cone.Project(Eigen::Vector3d(0.3, 0.1, 1.0), n) - Eigen::Vector3d(0.3, 0.1, 1.0)).norm(),
      1e-15);
  EXPECT_LT(cone.Project(Eigen::Vector3d(0.1, 0.0, -1.0), n).norm(), 1e-15);
  EXPECT_LT(
      (cone.Project(Eigen::Vector3d(2.0, 0.0, 1.0), n) - Eigen::Vector3d(0.8, 0.0, 1.6)).norm(),
      1e-15);
  EXPECT_THROW(FrictionCone(-0.1), std::invalid_argument);
  EXPECT_THROW(FrictionCone(std::nan("")), std::invalid_argument);
}

// w = [f; ((p - c) x f + sigma gamma n) / rho] for every model.
TEST(ContactWrenches, MatchContractFormula) {
  Contact c{Eigen::Vector3d(0.03, -0.01, 0.02), Eigen::Vector3d(-0.6, 0.0, -0.8)};
  WrenchFrame frame;
  frame.center = Eigen::Vector3d(0.01, 0.0, 0.0);
  frame.torque_scale = 0.05;
  const Eigen::Vector3d r = c.p_OC - frame.center;
  for (ContactModel model :
       {ContactModel::kFrictionless, ContactModel::kPointWithFriction, ContactModel::kSoftFinger}) {
    QualityOptions o;
    o.model = model;
    o.friction = 0.4;
    o.cone_edges = 5;
    o.torsional_friction = 0.01;
    const int per = WrenchesPerContact(o);
    EXPECT_EQ(per, model == ContactModel::kFrictionless        ? 1
                   : model == ContactModel::kPointWithFriction ? 5
                                                               : 10);
    Eigen::Matrix<double, 6, Eigen::Dynamic> w(6, per);
    ContactWrenches(c, o, frame, w);
    Eigen::Matrix3Xd edges(3, 5);
    FrictionCone(0.4).LinearizedEdges(c.nhat_OC, edges);
    for (int k = 0; k < per; ++k) {
      const Eigen::Vector3d f = model == ContactModel::kFrictionless        ? c.nhat_OC
                                : model == ContactModel::kPointWithFriction ? edges.col(k)
                                                                            : edges.col(k / 2);
      const double sigma = model == ContactModel::kSoftFinger ? (k % 2 == 0 ? 1.0 : -1.0) : 0.0;
      EXPECT_LT((w.col(k).head<3>() - f).norm(), 1e-15);
      const Eigen::Vector3d tau = (r.cross(f) + sigma * 0.01 * c.nhat_OC) / 0.05;
      EXPECT_LT((w.col(k).tail<3>() - tau).norm(), 1e-14);
    }
  }
}

TEST(QualityOptionsTest, IsValidNamesTheField) {
  std::string error;
  QualityOptions o;
  EXPECT_TRUE(o.IsValid(&error));
  o.friction = -0.1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("friction", 0), 0u) << error;
  o = QualityOptions{};
  o.cone_edges = 2;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("cone_edges", 0), 0u) << error;
  o = QualityOptions{};
  o.torsional_friction = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("torsional_friction", 0), 0u) << error;
  EXPECT_FALSE(o.IsValid(nullptr));
  EXPECT_EQ(ParseContactModel("soft_finger"), ContactModel::kSoftFinger);
  EXPECT_EQ(ParseContactModel("frictionless"), ContactModel::kFrictionless);
  EXPECT_EQ(ParseContactModel("point_with_friction"), ContactModel::kPointWithFriction);
  EXPECT_FALSE(ParseContactModel("sticky").has_value());
}

}  // namespace
}  // namespace trigrasp::quality

// The hand-level NLP of the optimiser (opt/internal/hand_margin_problem.h): analytic Jacobians
// against central differences, and the SO(3) left Jacobian of its wrist parametrisation.

#include "opt/internal/hand_margin_problem.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "opt/margin_nlp.h"
#include "planning/realize.h"
#include "planning/virtual_primitive.h"
#include "taxonomy/preform.h"
#include "tests/planning/planning_test_util.h"

namespace trigrasp::opt {
namespace {

using planning::testing::Barrett8;

// The hand-level NLP: analytic Jacobians (pad/point Jacobians, SO(3) chain, distance rows,
// curvature term) against central differences, at an IK configuration on a sphere and on a
// cylinder (exact signed distance, so the rows are smooth away from witness switches).
class HandProblemDerivativeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(HandProblemDerivativeTest, JacobiansMatchCentralDifferences) {
  const meshes::ObjectModel object = meshes::LoadObject(GetParam());
  const kinematics::HandModel& hand = Barrett8();
  const std::vector<taxonomy::Preform> preforms =
      taxonomy::MakePreforms(planning::VirtualPrimitive(object), {taxonomy::GraspType::kSpherical},
                             taxonomy::ComputeHandLayout(hand));
  const taxonomy::Preform& pf = preforms.front();
  taxonomy::PreformContacts pc;
  ASSERT_EQ(pf.ComputeContacts(object, pf.central(), &pc), taxonomy::PreformStatus::kOk);
  kinematics::HandData data(hand);
  kinematics::IkResult ik;
  planning::RealizeOptions ro;
  ro.match_normals = true;
  const planning::PlannedGrasp g =
      planning::RealizeGrasp(hand, pf, pf.central(), pc, ro, &data, &ik);
  std::vector<kinematics::PadId> pads;
  for (int i = 0; i < pf.num_contacts(); ++i) pads.push_back(pf.pad(i));
  // Warm start X_OH0 offset from the configuration so that the SO(3) chain is exercised (ξ ≠ 0).
  Eigen::Isometry3d X0 = g.X_OH;
  X0.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() *
                X0.linear();
  X0.translation() += Eigen::Vector3d(0.003, -0.002, 0.001);
  internal::HandProblemSettings hs;
  hs.table = true;
  hs.z_table = object.bounds().min().z();
  internal::HandMarginProblem problem(object, hand, pads, X0, hs);
  const Eigen::VectorXd z =
      problem.ParamsFromPose(g.X_OH, g.q.cwiseMax(hand.q_lower()).cwiseMin(hand.q_upper()));
  EXPECT_GT(z.segment<3>(3).norm(), 0.1);
  // The parametrisation reproduces the pose.
  EXPECT_LT((problem.WristPose(z).matrix() - g.X_OH.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  MarginSettings ms;
  ms.wrench.center = object.center();
  ms.wrench.torque_scale = object.torque_scale();
  const int nw = pf.num_contacts() * ms.wrench.cone_edges;
  Eigen::VectorXd x(z.size() + nw);
  x.head(z.size()) = z;
  for (int k = 0; k < nw; ++k) x[z.size() + k] = 0.02 * (1.0 + std::cos(0.7 * k));
  MarginEvaluation at, plus, minus;
  ASSERT_TRUE(EvaluateMarginNlp(&problem, ms, x, &at));
  const double h = 1e-7;
  for (int j = 0; j < z.size(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    ASSERT_TRUE(EvaluateMarginNlp(&problem, ms, xp, &plus));
    ASSERT_TRUE(EvaluateMarginNlp(&problem, ms, xm, &minus));
    const Eigen::VectorXd fd = (plus.constraints - minus.constraints) / (2 * h);
    for (int i = 0; i < fd.size(); ++i) {
      // Rows reach ~25 (torques carry 1/ρ); central differences of smooth rows are good to
      // ~1e-7 here, the curvature term (itself a 1e-5 m central difference) to ~1e-6 relative.
      EXPECT_NEAR(at.jacobian(i, j), fd[i], 2e-5 * std::max(1.0, std::abs(fd[i])))
          << "row " << i << " column " << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ExactObjects, HandProblemDerivativeTest,
                         ::testing::Values("sphere:0.04", "cylinder:0.035,0.14"));

TEST(So3LeftJacobianTest, MatchesTheExponentialMap) {
  const Eigen::Vector3d phi(0.3, -0.5, 0.8);
  const Eigen::Matrix3d Jl = internal::So3LeftJacobian(phi);
  const double h = 1e-6;
  auto expm = [](const Eigen::Vector3d& v) {
    return Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
  };
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(i);
    // Exp(φ + δ) Exp(φ)ᵀ ≈ Exp(J_l δ): compare the rotation vectors.
    const Eigen::AngleAxisd d(expm(phi + e) * expm(phi).transpose());
    const Eigen::Vector3d fd = d.angle() * d.axis() / h;
    EXPECT_LT((fd - Jl.col(i)).norm(), 1e-6);  // O(h) truncation of the one-sided difference
  }
}

}  // namespace
}  // namespace trigrasp::opt

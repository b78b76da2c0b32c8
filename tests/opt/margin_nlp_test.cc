// Tests of the ray-shooting margin NLP and its Ipopt backend on an analytic problem: three
// contacts on a sphere, parametrised by their spherical angles, in each of the three forms.

#include "opt/margin_nlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "opt/internal/wrench_jet.h"
#include "opt/ipopt_backend.h"

namespace trigrasp::opt {
namespace {

// Contacts on a sphere (centre c, radius R): z = (θ_i, φ_i), p = c + R u(θ, φ), n = −u.
// One side constraint: the first contact stays at polar angle ≥ 0.2 (g = θ_0 ≥ 0.2).
class SphereProblem : public MarginProblem {
 public:
  SphereProblem(int n, double radius, Eigen::Vector3d center)
      : n_(n), radius_(radius), center_(center) {}
  int num_params() const override { return 2 * n_; }
  int num_contacts() const override { return n_; }
  int num_constraints() const override { return 1; }
  void GetBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    lo->setConstant(2 * n_, -10.0);
    hi->setConstant(2 * n_, 10.0);
  }
  void GetConstraintBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    lo->setConstant(1, 0.2);
    hi->setConstant(1, 1e19);
  }
  bool Evaluate(const Eigen::VectorXd& z, std::vector<ContactJet>* contacts, Eigen::VectorXd* g,
                Eigen::MatrixXd* dg_dz) override {
    contacts->resize(n_);
    for (int i = 0; i < n_; ++i) {
      const double th = z[2 * i], ph = z[2 * i + 1];
      const Eigen::Vector3d u(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                              std::cos(th));
      const Eigen::Vector3d du_dth(std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph),
                                   -std::sin(th));
      const Eigen::Vector3d du_dph(-std::sin(th) * std::sin(ph), std::sin(th) * std::cos(ph), 0);
      ContactJet& c = (*contacts)[i];
      c.p_OC = center_ + radius_ * u;
      c.nhat_OC = -u;
      c.dp_dz.setZero(3, 2 * n_);
      c.dn_dz.setZero(3, 2 * n_);
      c.dp_dz.col(2 * i) = radius_ * du_dth;
      c.dp_dz.col(2 * i + 1) = radius_ * du_dph;
      c.dn_dz.col(2 * i) = -du_dth;
      c.dn_dz.col(2 * i + 1) = -du_dph;
    }
    g->setConstant(1, z[0]);
    dg_dz->setZero(1, 2 * n_);
    (*dg_dz)(0, 0) = 1.0;
    return true;
  }

 private:
  int n_;
  double radius_;
  Eigen::Vector3d center_;
};

MarginSettings SphereSettings() {
  MarginSettings s;
  s.wrench.friction = 0.5;
  s.wrench.cone_edges = 8;
  s.wrench.center = Eigen::Vector3d(0.01, -0.02, 0.03);
  s.wrench.torque_scale = 0.04;
  return s;
}

TEST(WrenchJetTest, DerivativesMatchCentralDifferences) {
  internal::WrenchSettings ws;
  ws.friction = 0.7;
  ws.cone_edges = 6;
  ws.center = Eigen::Vector3d(0.1, 0.2, -0.1);
  ws.torque_scale = 0.3;
  const Eigen::Vector3d p(0.3, -0.1, 0.25);
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.9, 0.4).normalized();
  std::vector<internal::WrenchJet> jets, plus, minus;
  internal::ContactWrenchJets(p, n, ws, &jets);
  ASSERT_EQ(jets.size(), 6u);
  // Normal component of every edge force is exactly n (contract §2: not re-normalised).
  for (const auto& jet : jets) EXPECT_NEAR(jet.w.head<3>().dot(n), 1.0, 1e-12);
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(j);
    internal::ContactWrenchJets(p + e, n, ws, &plus);
    internal::ContactWrenchJets(p - e, n, ws, &minus);
    for (int k = 0; k < 6; ++k) {
      // Central differences: truncation O(h²)·|w'''| ≈ 1e-12, rounding ≈ 1e-16/h = 1e-10.
      EXPECT_LT(((plus[k].w - minus[k].w) / (2 * h) - jets[k].dw_dp.col(j)).norm(), 1e-7);
    }
    internal::ContactWrenchJets(p, n + e, ws, &plus);
    internal::ContactWrenchJets(p, n - e, ws, &minus);
    for (int k = 0; k < 6; ++k) {
      EXPECT_LT(((plus[k].w - minus[k].w) / (2 * h) - jets[k].dw_dn.col(j)).norm(), 1e-7);
    }
  }
}

class MarginFormulationTest : public ::testing::TestWithParam<MarginFormulation> {};

TEST_P(MarginFormulationTest, JacobianMatchesCentralDifferences) {
  SphereProblem problem(3, 0.05, Eigen::Vector3d(0.01, -0.02, 0.03));
  MarginSettings settings = SphereSettings();
  settings.formulation = GetParam();
  const bool gauge = GetParam() == MarginFormulation::kGauge;
  const bool envelope = GetParam() == MarginFormulation::kEnvelope;
  const int nz = 6, nw = envelope ? 0 : 24, n = nz + nw + (gauge || envelope ? 0 : 1);
  Eigen::VectorXd x(n);
  x.head(nz) << 0.9, 0.1, 1.7, 2.0, 1.2, 4.1;
  for (int k = 0; k < nw; ++k) x[nz + k] = 0.5 * (1.0 + std::sin(1.3 * k)) / nw;
  if (!gauge && !envelope) x[n - 1] = 0.7;
  MarginEvaluation at, plus, minus;
  ASSERT_TRUE(EvaluateMarginNlp(&problem, settings, x, &at));
  ASSERT_EQ(at.constraints.size(), envelope ? 1 : gauge ? 7 : 8);
  ASSERT_EQ(at.jacobian.cols(), n);
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    ASSERT_TRUE(EvaluateMarginNlp(&problem, settings, xp, &plus));
    ASSERT_TRUE(EvaluateMarginNlp(&problem, settings, xm, &minus));
    const Eigen::VectorXd fd = (plus.constraints - minus.constraints) / (2 * h);
    // Entries are O(1..30) (torques carry 1/ρ = 25); central differences are accurate to
    // ~1e-9 here, so 1e-6 absolute separates a wrong derivative from rounding.
    EXPECT_LT((fd - at.jacobian.col(j)).cwiseAbs().maxCoeff(), 1e-6) << "column " << j;
    // The objective: linear in (λ, t) or Σμ; the envelope form's −J_normalized is smooth while
    // the LP keeps its exit facet (it does within h here). |∂| = O(10), accuracy ~1e-9.
    const double fd_f = (plus.objective - minus.objective) / (2 * h);
    EXPECT_NEAR(fd_f, at.objective_gradient[j], 1e-6 * (1 + std::abs(fd_f))) << "column " << j;
  }
}

TEST_P(MarginFormulationTest, IpoptRaisesMarginFromAPoorStart) {
  SphereProblem problem(3, 0.05, Eigen::Vector3d(0.01, -0.02, 0.03));
  MarginSettings settings = SphereSettings();
  settings.formulation = GetParam();
  settings.time_limit_s = 5.0;
  settings.max_iterations = 200;
  // Three contacts bunched on one side of the sphere: not force closure.
  Eigen::VectorXd z0(6);
  z0 << 1.2, 0.0, 1.4, 0.6, 1.6, 1.2;
  const MarginSolution sol = IpoptBackend::Solve(&problem, settings, z0);
  ASSERT_TRUE(sol.solved) << sol.details.status_name << " " << sol.details.message;
  // The envelope form reaches force closure but need not converge: J_normalized is flat (→ 1)
  // where P nears O and kinks where the LP's exit facet changes.
  if (GetParam() != MarginFormulation::kEnvelope) {
    EXPECT_TRUE(sol.details.application_status == 0 || sol.details.application_status == 1)
        << sol.details.status_name;
  }
  EXPECT_GT(sol.details.iterations, 0);
  // Three frictional contacts on a sphere can reach force closure (t > 1).
  EXPECT_GT(sol.t, 1.0);
  // Side constraint θ_0 ≥ 0.2 holds to the constraint tolerance.
  EXPECT_GE(sol.z[0], 0.2 - 1e-6);
  // λ on the simplex (ray parameter), or μ ≥ 0 with Σμ = 1/t (gauge); no multipliers (envelope).
  if (GetParam() == MarginFormulation::kEnvelope) {
    EXPECT_EQ(sol.lambda.size(), 0);
    return;
  }
  if (GetParam() == MarginFormulation::kRayParameter) {
    EXPECT_NEAR(sol.lambda.sum(), 1.0, 1e-6);
  } else {
    // t = 1/φ exactly (φ may reach 0: three contacts can centre P on O, J = +∞).
    EXPECT_NEAR(1.0 / sol.t, sol.lambda.sum(), 1e-12);
  }
  EXPECT_GE(sol.lambda.minCoeff(), -1e-8);
}

INSTANTIATE_TEST_SUITE_P(EveryForm, MarginFormulationTest,
                         ::testing::Values(MarginFormulation::kRayParameter,
                                           MarginFormulation::kGauge,
                                           MarginFormulation::kEnvelope));

TEST(MarginNlpTest, WrongStartSizeThrows) {
  SphereProblem problem(3, 0.05, Eigen::Vector3d::Zero());
  EXPECT_THROW(IpoptBackend::Solve(&problem, SphereSettings(), Eigen::VectorXd::Zero(5)),
               std::invalid_argument);
}

}  // namespace
}  // namespace trigrasp::opt

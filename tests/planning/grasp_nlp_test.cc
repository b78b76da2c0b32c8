// The optimiser's grasp NLP (planning/internal/grasp_nlp.h): every row's exact first derivative
// against central differences, on meshes (YCB scans, the procedural cup) and on the analytic
// primitives, at configurations the shared acceptance check accepts, moved off them so that
// the wrist twist and every row type are exercised; and that a solution the NLP calls feasible,
// with nothing left outside its active set, passes the acceptance check.

#include "planning/internal/grasp_nlp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_collision.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "opt/ipopt_backend.h"
#include "opt/margin_nlp.h"
#include "planning/acceptance.h"
#include "planning/internal/contact_jacobians.h"
#include "planning/plan_request.h"
#include "planning/realize.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning::internal {
namespace {

const kinematics::HandModel& Barrett8() {
  static const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  return hand;
}

std::string Ycb(const std::string& name) {
  return std::string(TRIGRASP_SOURCE_DIR) + "/meshes/data/ycb/" + name + ".obj";
}

// An accepted grasp of the object (the first of a fixed random stream), with its preform.
struct Accepted {
  std::vector<taxonomy::Preform> preforms;
  int preform = -1;
  GraspConfiguration config;
};

std::optional<Accepted> FindAccepted(const meshes::ObjectModel& object,
                                     const kinematics::HandModel& hand, const PlanRequest& request,
                                     std::uint64_t seed) {
  Accepted a;
  a.preforms = taxonomy::MakePreforms(request.virtual_primitive, request.GraspTypesToTry(),
                                      taxonomy::ComputeHandLayout(hand));
  kinematics::HandData data(hand);
  const kinematics::SelfCollisionChecker self = MakeAcceptanceSelfChecker(hand);
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 2000; ++i) {
    const int k = static_cast<int>(rng() % a.preforms.size());
    const taxonomy::Preform& pf = a.preforms[k];
    taxonomy::PreformVector theta = pf.central();
    for (int j = 0; j < pf.num_params(); ++j) {
      theta[j] = std::uniform_real_distribution<double>(pf.lower()[j], pf.upper()[j])(rng);
    }
    taxonomy::PreformContacts pc;
    if (pf.ComputeContacts(object, theta, &pc) != taxonomy::PreformStatus::kOk) continue;
    kinematics::IkResult ik;
    PlannedGrasp g = RealizeGrasp(hand, pf, theta, pc, {}, &data, &ik);
    g.quality = ReportedQuality(object, g, request.quality);
    if (!CheckAcceptance(object, hand, self, g, request.acceptance, &data).accepted) continue;
    a.preform = k;
    a.config = {theta, g.X_OH, g.q};
    return a;
  }
  return std::nullopt;
}

class GraspNlpDerivativeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(GraspNlpDerivativeTest, JacobianMatchesCentralDifferences) {
  const meshes::ObjectModel object = meshes::LoadObject(GetParam());
  const kinematics::HandModel& hand = Barrett8();
  PlanRequest request = MakePlanRequest(object, hand);
  request.acceptance.table = true;
  const std::optional<Accepted> a = FindAccepted(object, hand, request, 7);
  ASSERT_TRUE(a.has_value()) << "no accepted grasp in 2000 samples";
  const taxonomy::Preform& pf = a->preforms[a->preform];
  const kinematics::SelfCollisionChecker self(hand, /*include_palm=*/true, /*cutoff_m=*/0.01);
  GraspNlpSettings s;
  s.activation_distance_m = 0.015;  // many rows of every kind
  s.max_sample_rows_per_link = 4;
  s.max_vertex_rows_per_link = 4;
  // A table 5 mm below the hand's lowest hull vertex: the links near it get rows.
  kinematics::HandData data(hand);
  kinematics::ForwardKinematics(hand, a->config.q, &data, kinematics::FkLevel::kPoses);
  double z_low = std::numeric_limits<double>::infinity();
  for (int l = 0; l < hand.num_links(); ++l) {
    const Eigen::Matrix3Xd& v = hand.link(l).hull.vertices;
    if (v.cols() == 0) continue;
    z_low = std::min(z_low, (a->config.X_OH * data.X_HL[l] * v).row(2).minCoeff());
  }
  s.table = true;
  s.z_table = z_low - 0.005;
  GraspNlp nlp(object, hand, pf, &self, s);
  ASSERT_TRUE(nlp.SetStart(a->config));
  EXPECT_GT(nlp.num_touch_rows(), 0);
  EXPECT_GT(nlp.num_sample_rows(), 0);
  EXPECT_GT(nlp.num_vertex_rows(), 0);
  EXPECT_GT(nlp.num_self_rows(), 0);
  EXPECT_GT(nlp.num_table_rows(), 0);
  // Move off the start: the wrist twist's SO(3) chain (ξ_r ≠ 0), θ and q inside their bounds.
  Eigen::VectorXd z = nlp.Params(a->config);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01(0, 1);
  for (int j = 0; j < pf.num_params(); ++j) {
    const double range = pf.upper()[j] - pf.lower()[j];
    z[j] = std::clamp(z[j] + 0.002 * range * n01(rng), pf.lower()[j] + 1e-6 * range,
                      pf.upper()[j] - 1e-6 * range);
  }
  for (int j = 0; j < 3; ++j) z[pf.num_params() + j] += 5e-4 * n01(rng);
  for (int j = 3; j < 6; ++j) z[pf.num_params() + j] += 0.05 * n01(rng);
  const int nq = hand.num_dofs();
  for (int j = 0; j < nq; ++j) {
    double& q = z[z.size() - nq + j];
    q = std::clamp(q + 0.01 * n01(rng), hand.q_lower()[j] + 1e-3, hand.q_upper()[j] - 1e-3);
  }
  opt::MarginSettings ms;
  ms.wrench.center = object.center();
  ms.wrench.torque_scale = object.torque_scale();
  const int nw = pf.num_contacts() * ms.wrench.cone_edges;
  Eigen::VectorXd x(z.size() + nw);
  x.head(z.size()) = z;
  for (int k = 0; k < nw; ++k) x[z.size() + k] = 0.02 * (1.0 + std::cos(0.7 * k));
  opt::MarginEvaluation at, plus, minus;
  ASSERT_TRUE(opt::EvaluateMarginNlp(&nlp, ms, x, &at));
  const int self0 = 6 + nlp.self_row(), self1 = self0 + nlp.num_self_rows();
  for (int j = 0; j < x.size(); ++j) {
    for (const bool self_rows : {false, true}) {
      // FCL's GJK/EPA distances are accurate to ~1e-9 m here, so the self rows take a larger
      // step; every other row is exact to rounding, with step 1e-7.
      const double h = self_rows ? 1e-5 : 1e-7;
      Eigen::VectorXd xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      ASSERT_TRUE(opt::EvaluateMarginNlp(&nlp, ms, xp, &plus));
      ASSERT_TRUE(opt::EvaluateMarginNlp(&nlp, ms, xm, &minus));
      for (int r = 0; r < at.constraints.size(); ++r) {
        if ((r >= self0 && r < self1) != self_rows) continue;
        const double an = at.jacobian(r, j);
        const double central = (plus.constraints[r] - minus.constraints[r]) / (2 * h);
        const double forward = (plus.constraints[r] - at.constraints[r]) / h;
        const double backward = (at.constraints[r] - minus.constraints[r]) / h;
        // A piecewise-smooth row (a hit crossing a triangle edge, a new nearest feature, a
        // facet or vertex switch) may have a kink within h: one of the one-sided differences
        // then still measures the piece the analytic derivative belongs to.
        const double tol = (self_rows ? 1e-4 : 2e-5) * (1 + std::abs(an));
        const bool ok = std::abs(central - an) <= tol || std::abs(forward - an) <= tol ||
                        std::abs(backward - an) <= tol;
        EXPECT_TRUE(ok) << "row " << r << " column " << j << ": analytic " << an << ", central "
                        << central << ", forward " << forward << ", backward " << backward;
      }
    }
  }
}

// Ipopt from an accepted grasp, the active set extended at each solution until nothing near
// the object is left out (ExtendActiveSet adds nothing and no touch point moves). A solution that
// then satisfies every row passes every geometric check of CheckAcceptance: reach (the touch
// point on its contact, where LinkTouchPoint measures), surface (ray hits), penetration (every
// point within the activation distance holds sd ≥ −δ, δ < the limit; the others are farther
// out), table, joint limits (bounds). Force closure is the margin's business, not a row's.
TEST(GraspNlpTest, FeasibleSolutionsWithACompleteActiveSetPassAcceptance) {
  int checked = 0;
  for (const std::string& source :
       {Ycb("005_tomato_soup_can"), Ycb("013_apple"), std::string("cup"),
        std::string("cylinder:0.035,0.14"), std::string("sphere:0.04"),
        std::string("box:0.05,0.05,0.12")}) {
    const meshes::ObjectModel object = meshes::LoadObject(source);
    const kinematics::HandModel& hand = Barrett8();
    const PlanRequest request = MakePlanRequest(object, hand);
    const std::optional<Accepted> a = FindAccepted(object, hand, request, 11);
    ASSERT_TRUE(a.has_value()) << source;
    const taxonomy::Preform& pf = a->preforms[a->preform];
    const kinematics::SelfCollisionChecker self(hand, /*include_palm=*/true);
    GraspNlpSettings s;  // the optimiser's allowance: half of the acceptance limit
    s.penetration_allowance_m = 0.5 * request.acceptance.max_penetration_m;
    // Every near point becomes a row at once, so that the set is complete after few rounds.
    s.max_sample_rows_per_link = 100000;
    s.max_vertex_rows_per_link = 100000;
    GraspNlp nlp(object, hand, pf, &self, s);
    ASSERT_TRUE(nlp.SetStart(a->config)) << source;
    opt::MarginSettings ms;
    ms.wrench.friction = request.quality.friction;
    ms.wrench.cone_edges = request.quality.cone_edges;
    ms.wrench.center = object.center();
    ms.wrench.torque_scale = object.torque_scale();
    ms.max_iterations = 60;
    ms.time_limit_s = 30;
    Eigen::VectorXd z = nlp.Params(a->config);
    for (int round = 0; round < 10; ++round) {
      const opt::MarginSolution sol = opt::IpoptBackend::Solve(&nlp, ms, z);
      ASSERT_TRUE(sol.solved) << source << ": " << sol.details.status_name;
      z = sol.z;
      if (nlp.ExtendActiveSet(z) > 0) continue;
      if (sol.max_constraint_violation > 1e-6) break;  // not feasible: nothing to check
      PlannedGrasp g;
      ASSERT_TRUE(nlp.GraspAt(z, &g)) << source;
      g.quality = ReportedQuality(object, g, request.quality);
      kinematics::HandData data(hand);
      const AcceptanceReport rep =
          CheckAcceptance(object, hand, self, g, request.acceptance, &data);
      EXPECT_TRUE(rep.reach_ok && rep.surface_ok && rep.penetration_ok && rep.table_ok &&
                  rep.limits_ok && rep.self_collision_ok)
          << source << ": " << rep.reason << " (reach " << rep.max_reach_error_m
          << " m, penetration " << rep.max_penetration_m << " m)";
      ++checked;
      std::printf("feasible with a complete active set: %s\n", source.c_str());
      break;
    }
  }
  // Not vacuous: at least half of the starts end feasible with a complete active set.
  EXPECT_GE(checked, 3);
}

INSTANTIATE_TEST_SUITE_P(MeshesAndPrimitives, GraspNlpDerivativeTest,
                         ::testing::Values(Ycb("005_tomato_soup_can"), Ycb("013_apple"),
                                           Ycb("025_mug"), Ycb("011_banana"), "cup", "sphere:0.04",
                                           "cylinder:0.035,0.14", "cone:0.045,0.02,0.14",
                                           "box:0.05,0.05,0.12"));

}  // namespace
}  // namespace trigrasp::planning::internal

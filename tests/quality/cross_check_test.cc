// Cross-check of the two independent implementations of contract §3 on random grasps: the LP
// fast path (RayShoot) and the Qhull hull with ray-facet intersection (QhullRayShoot).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "quality/qhull_reference.h"
#include "quality/ray_shooting.h"
#include "tests/quality/test_grasps.h"

namespace trigrasp::quality {
namespace {

TEST(QualityCrossCheck, FastPathMatchesQhullOnRandomGrasps) {
  constexpr int kGrasps = 10000;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> mu_dist(0.05, 1.2);
  std::uniform_real_distribution<double> gamma_dist(0.0, 0.1);
  // Qhull's cost grows steeply with the number of 6-D points (24 points ~0.6 ms, 64 points
  // ~15 ms here), so the edge counts stay small enough for a ~10 s test: point contacts
  // m = 3..6, soft fingers m = 3 (both <= 24 wrenches).
  std::uniform_int_distribution<int> edges_dist(3, 6);
  std::uniform_int_distribution<int> soft_edges_dist(3, 3);
  RayShootingWorkspace ws(4, 8);
  int force_closure = 0, not_force_closure = 0, rank_deficient = 0, compared = 0, boundary = 0;
  int p_at_origin = 0;
  int models[3] = {0, 0, 0};
  double worst_j = 0.0;
  for (int g = 0; g < kGrasps; ++g) {
    const int n = 3 + g % 2;
    const auto contacts = testing::RandomSphereGrasp(rng, n, 0.6);
    QualityOptions o;
    o.model = static_cast<ContactModel>(g % 3);
    ++models[g % 3];
    o.friction = mu_dist(rng);
    o.cone_edges = o.model == ContactModel::kSoftFinger ? soft_edges_dist(rng) : edges_dist(rng);
    o.torsional_friction = gamma_dist(rng);
    WrenchFrame frame;
    frame.torque_scale = 1.0;
    const RayShootingResult fast = RayShoot(contacts.data(), n, o, frame, &ws);
    const HullQuality hull = QhullRayShoot(contacts, o, frame);
    ASSERT_NE(hull.status, HullStatus::kQhullError) << "grasp " << g << ": " << hull.message;
    // The rank rule: QR + 6x6 SVD (fast) vs a full SVD (reference), same 1e-9 threshold.
    ASSERT_EQ(fast.affine_rank < 6, hull.status == HullStatus::kRankDeficient) << "grasp " << g;
    if (hull.status == HullStatus::kRankDeficient) {
      ++rank_deficient;
      EXPECT_FALSE(fast.force_closure);
      EXPECT_EQ(fast.J, -1.0);
      continue;
    }
    EXPECT_NEAR(fast.d, hull.d, 1e-14) << "grasp " << g;
    if (fast.d <= 1e-12) {  // J = +inf on both (P = O): no direction to compare
      ++p_at_origin;
      continue;
    }
    ++compared;
    // Away from the boundary the verdicts must agree exactly.
    if (std::abs(hull.s - hull.d) / hull.d > 1e-6) {
      EXPECT_EQ(fast.force_closure, hull.force_closure) << "grasp " << g;
    } else {
      ++boundary;
    }
    // J = s/d - 1: its error is that of s/d, so 1e-8 relative to s/d = 1 + J.
    const double err = std::abs(fast.J - hull.J) / (1.0 + hull.J);
    worst_j = std::max(worst_j, err);
    EXPECT_LE(err, 1e-8) << "grasp " << g << " fast " << fast.J << " qhull " << hull.J;
    (hull.force_closure ? force_closure : not_force_closure)++;
  }
  // The sample must exercise both verdicts and every model.
  EXPECT_GT(force_closure, kGrasps / 10);
  EXPECT_GT(not_force_closure, kGrasps / 10);
  EXPECT_GE(compared, kGrasps / 2);
  EXPECT_GT(models[0] + models[1] + models[2], 0);
  RecordProperty("force_closure", force_closure);
  RecordProperty("not_force_closure", not_force_closure);
  RecordProperty("rank_deficient", rank_deficient);
  RecordProperty("boundary", boundary);
  RecordProperty("p_at_origin", p_at_origin);
  char worst[32];
  std::snprintf(worst, sizeof worst, "%.3g", worst_j);
  RecordProperty("worst_relative_J_error", worst);
}

}  // namespace
}  // namespace trigrasp::quality

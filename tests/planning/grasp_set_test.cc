// Grasp sets: the nearness rule at its limits (1 cm, 15 degrees, type), the collector's offer
// rules (join, replace a near worse grasp, drop a near better one, evict the worst when full),
// and on random offer streams the invariants: kept grasps pairwise non-near, sorted best first,
// at most K, the best offered grasp always kept.

#include "planning/grasp_set.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

namespace trigrasp::planning {
namespace {

constexpr double kDeg = M_PI / 180.0;

PlannedGrasp Grasp(taxonomy::GraspType type, const Eigen::Vector3d& p, double angle_rad, double jn,
                   const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  PlannedGrasp g;
  g.type = type;
  g.X_OH = Eigen::Translation3d(p) * Eigen::AngleAxisd(angle_rad, axis.normalized());
  g.quality.J_normalized = jn;
  g.quality.J = jn / (1 - jn);  // J from J_normalized for a force-closure grasp (s > d)
  return g;
}

const taxonomy::GraspType kSph = taxonomy::GraspType::kSpherical;
const taxonomy::GraspType kPinch = taxonomy::GraspType::kPinch;

TEST(NearGrasps, LimitsOfTheRule) {
  const DiversityOptions rule;  // 1 cm, 15 deg
  const PlannedGrasp a = Grasp(kSph, {0, 0, 0}, 0, 0.5);
  EXPECT_TRUE(NearGrasps(a, Grasp(kSph, {0.0099, 0, 0}, 0, 0.4), rule));
  EXPECT_FALSE(NearGrasps(a, Grasp(kSph, {0.0101, 0, 0}, 0, 0.4), rule));
  EXPECT_TRUE(NearGrasps(a, Grasp(kSph, {0, 0, 0}, 14.9 * kDeg, 0.4, {1, 1, 0}), rule));
  EXPECT_FALSE(NearGrasps(a, Grasp(kSph, {0, 0, 0}, 15.1 * kDeg, 0.4, {1, 1, 0}), rule));
  // Both closer than the limits, but another grasp type: never near.
  EXPECT_FALSE(NearGrasps(a, Grasp(kPinch, {0, 0, 0}, 0, 0.4), rule));
  // Symmetric.
  const PlannedGrasp b = Grasp(kSph, {0.005, 0.004, 0}, 10 * kDeg, 0.1, {0, 1, 0});
  EXPECT_EQ(NearGrasps(a, b, rule), NearGrasps(b, a, rule));
  DiversityOptions bad;
  bad.min_angle_rad = -1;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "min_angle_rad: must be finite and >= 0");
}

TEST(GraspCollector, OfferRules) {
  GraspCollector set(2, DiversityOptions{});
  using O = GraspCollector::Outcome;
  EXPECT_EQ(set.Offer(Grasp(kSph, {0, 0, 0}, 0, 0.3)), O::kJoined);
  EXPECT_EQ(set.Offer(Grasp(kSph, {0.005, 0, 0}, 0, 0.2)), O::kDropped);   // near, worse
  EXPECT_EQ(set.Offer(Grasp(kSph, {0.005, 0, 0}, 0, 0.4)), O::kReplaced);  // near, better
  ASSERT_EQ(set.size(), 1);
  EXPECT_EQ(set.grasps()[0].quality.J_normalized, 0.4);
  EXPECT_EQ(set.Offer(Grasp(kPinch, {0.005, 0, 0}, 0, 0.1)), O::kJoined);  // other type
  EXPECT_TRUE(set.full());
  EXPECT_EQ(set.Offer(Grasp(kSph, {0.1, 0, 0}, 0, 0.05)), O::kDropped);  // full, worst
  EXPECT_EQ(set.Offer(Grasp(kSph, {0.1, 0, 0}, 0, 0.2)), O::kReplaced);  // full, evicts 0.1
  ASSERT_EQ(set.size(), 2);
  EXPECT_EQ(set.grasps()[0].quality.J_normalized, 0.4);
  EXPECT_EQ(set.grasps()[1].quality.J_normalized, 0.2);
  EXPECT_EQ(set.grasps()[1].type, kSph);
  // A grasp near two kept ones and better than both replaces both.
  GraspCollector two(3, DiversityOptions{});
  two.Offer(Grasp(kSph, {0, 0, 0}, 0, 0.3));
  two.Offer(Grasp(kSph, {0.012, 0, 0}, 0, 0.2));
  EXPECT_EQ(two.Offer(Grasp(kSph, {0.006, 0, 0}, 0, 0.5)), O::kReplaced);
  ASSERT_EQ(two.size(), 1);
  // Equal scores keep the earlier grasp, also in the order.
  GraspCollector ties(3, DiversityOptions{});
  ties.Offer(Grasp(kSph, {0, 0, 0}, 0, 0.3));
  EXPECT_EQ(ties.Offer(Grasp(kSph, {0.001, 0, 0}, 0, 0.3)), O::kDropped);
  ties.Offer(Grasp(kPinch, {0, 0, 0}, 0, 0.3));
  EXPECT_EQ(ties.grasps()[0].type, kSph);
  EXPECT_EQ(ties.grasps()[1].type, kPinch);
  EXPECT_THROW(GraspCollector(0, DiversityOptions{}), std::invalid_argument);
}

TEST(GraspCollector, RandomStreamsKeepTheInvariants) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(0, 0.04), jn(0, 1), ang(0, 40 * kDeg);
  const DiversityOptions rule;
  for (int run = 0; run < 200; ++run) {
    const int k = 1 + run % 9;
    GraspCollector set(k, rule);
    std::vector<PlannedGrasp> offered;
    for (int i = 0; i < 60; ++i) {
      PlannedGrasp g = Grasp(i % 3 ? kSph : kPinch, {pos(rng), pos(rng), 0}, ang(rng), jn(rng),
                             {jn(rng), jn(rng), 1});
      offered.push_back(g);
      set.Offer(g);
    }
    const std::vector<PlannedGrasp>& kept = set.grasps();
    ASSERT_LE(set.size(), k);
    for (size_t i = 0; i < kept.size(); ++i) {
      for (size_t j = i + 1; j < kept.size(); ++j) {
        EXPECT_FALSE(NearGrasps(kept[i], kept[j], rule)) << "run " << run;
        EXPECT_GE(kept[i].quality.J_normalized, kept[j].quality.J_normalized);
      }
    }
    // The best offered grasp is always kept: nothing beats it, so nothing removes it.
    double best = -1;
    for (const PlannedGrasp& g : offered) best = std::max(best, g.quality.J_normalized);
    ASSERT_FALSE(kept.empty());
    EXPECT_EQ(kept.front().quality.J_normalized, best);
  }
}

}  // namespace
}  // namespace trigrasp::planning

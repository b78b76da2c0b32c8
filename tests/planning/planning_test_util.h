#pragma once
// Helpers shared by the planning tests: the bundled 8-joint BarrettHand, loaded once, the
// bitwise comparison of two plans, and a brute-force overlap of the hand's link hulls.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/plan_result.h"

namespace trigrasp::planning::testing {

/// The barrett8 hand, loaded on first use (models are immutable: one serves every test).
inline const kinematics::HandModel& Barrett8() {
  static const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  return hand;
}

/// Bitwise equality of two plans: the same computation on the same inputs (another thread, or
/// another way in, like the front door).
inline void ExpectSamePlan(const PlanResult& a, const PlanResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.stats.quality_evaluations, b.stats.quality_evaluations);
  EXPECT_EQ(a.stats.solver_iterations, b.stats.solver_iterations);
  EXPECT_EQ(a.stats.seeds_tried, b.stats.seeds_tried);
  ASSERT_EQ(a.grasp.has_value(), b.grasp.has_value());
  if (!a.grasp) return;
  EXPECT_EQ(a.grasp->type, b.grasp->type);
  EXPECT_EQ(a.grasp->preform, b.grasp->preform);
  EXPECT_TRUE(a.grasp->X_OH.matrix() == b.grasp->X_OH.matrix());
  EXPECT_TRUE(a.grasp->q == b.grasp->q);
  EXPECT_EQ(a.grasp->quality.J, b.grasp->quality.J);
  EXPECT_EQ(a.grasp->quality.J_normalized, b.grasp->quality.J_normalized);
  ASSERT_EQ(a.grasp->contacts.size(), b.grasp->contacts.size());
  for (std::size_t i = 0; i < a.grasp->contacts.size(); ++i) {
    EXPECT_TRUE(a.grasp->contacts[i].p_OC == b.grasp->contacts[i].p_OC);
    EXPECT_TRUE(a.grasp->contacts[i].nhat_OC == b.grasp->contacts[i].nhat_OC);
  }
}

/// Overlap of the projections of two vertex sets on the unit axis u (negative: a gap along u).
inline double Overlap(const Eigen::Matrix3Xd& va, const Eigen::Matrix3Xd& vb,
                      const Eigen::Vector3d& u) {
  const Eigen::RowVectorXd pa = u.transpose() * va, pb = u.transpose() * vb;
  return std::min(pa.maxCoeff() - pb.minCoeff(), pb.maxCoeff() - pa.minCoeff());
}

/// Penetration depth of two convex hulls given by their vertices (one frame), by brute force on
/// the separating-axis form: the minimum over unit axes u of the projections' overlap, searched
/// over 4000 directions spread on the sphere, then refined by a pattern search down to 1e-6 rad
/// (at the minimum the overlap is flat to first order, so that leaves an error far below 1 um).
/// Negative: separated along the best axis.
inline double BruteForceDepth(const Eigen::Matrix3Xd& va, const Eigen::Matrix3Xd& vb) {
  constexpr int kDirections = 4000;
  Eigen::Vector3d best_u = Eigen::Vector3d::UnitZ();
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kDirections; ++i) {  // Fibonacci sphere
    const double z = 1.0 - 2.0 * (i + 0.5) / kDirections, r = std::sqrt(1.0 - z * z);
    const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3d u(r * std::cos(phi), r * std::sin(phi), z);
    const double o = Overlap(va, vb, u);
    if (o < best) {
      best = o;
      best_u = u;
    }
  }
  for (double step = 0.05; step > 1e-6; step *= 0.5) {
    for (bool improved = true; improved;) {
      improved = false;
      const Eigen::Vector3d t1 = best_u.unitOrthogonal(), t2 = best_u.cross(t1);
      const Eigen::Vector3d moves[] = {t1, -t1, t2, -t2};
      for (const Eigen::Vector3d& d : moves) {
        const Eigen::Vector3d u = (best_u + step * d).normalized();
        const double o = Overlap(va, vb, u);
        if (o < best) {
          best = o;
          best_u = u;
          improved = true;
        }
      }
    }
  }
  return best;
}

/// Deepest overlap (BruteForceDepth of the hulls, hand frame) of two links of different fingers or
/// of a finger link and the palm at q, over the pairs apart in the reference pose (pairs seated in
/// each other there, like a knuckle in the palm, are the hand's construction); 0 when none overlap.
inline double DeepestSelfOverlap(const kinematics::HandModel& hand, const Eigen::VectorXd& q) {
  kinematics::HandData ref(hand), at(hand);
  kinematics::ForwardKinematics(hand, hand.q_reference(), &ref, kinematics::FkLevel::kPoses);
  kinematics::ForwardKinematics(hand, q, &at, kinematics::FkLevel::kPoses);
  auto depth = [&](const kinematics::HandData& d, int a, int b) {
    const kinematics::LinkHull& ha = hand.link(a).hull;
    const kinematics::LinkHull& hb = hand.link(b).hull;
    const Eigen::Vector3d ca = d.X_HL[a] * ha.center, cb = d.X_HL[b] * hb.center;
    if ((ca - cb).norm() > ha.radius + hb.radius) return -1.0;  // bounding spheres apart
    const Eigen::Matrix3Xd va = d.X_HL[a] * ha.vertices, vb = d.X_HL[b] * hb.vertices;
    return BruteForceDepth(va, vb);
  };
  double deepest = 0;
  for (int a = 0; a < hand.num_links(); ++a) {
    for (int b = a + 1; b < hand.num_links(); ++b) {
      if (hand.link(a).hull.empty() || hand.link(b).hull.empty()) continue;
      const int fa = hand.link(a).finger, fb = hand.link(b).finger;
      const bool pair = (fa >= 0 && fb >= 0 && fa != fb) || (a == 0 && fb >= 0);
      if (!pair || depth(ref, a, b) >= 0) continue;
      deepest = std::max(deepest, depth(at, a, b));
    }
  }
  return deepest;
}

/// Every link carrying a role pad whose hull comes within `touch_m` of the object (the minimum of
/// the object's signed distance over all of the link's hull samples) holds a contact of `g`.
inline void ExpectEveryTouchingLinkHoldsAContact(const meshes::ObjectModel& object,
                                                 const kinematics::HandModel& hand,
                                                 const PlannedGrasp& g, double touch_m) {
  kinematics::HandData data(hand);
  kinematics::ForwardKinematics(hand, g.q, &data, kinematics::FkLevel::kPoses);
  for (int p = 0; p < kinematics::kNumPads; ++p) {
    const int link = hand.pad(static_cast<kinematics::PadId>(p)).link;
    const kinematics::LinkHull& hull = hand.link(link).hull;
    const Eigen::Isometry3d X_OL = g.X_OH * data.X_HL[link];
    double nearest = std::numeric_limits<double>::infinity();
    for (int s = 0; s < hull.samples.cols(); ++s) {
      nearest = std::min(
          nearest, object.SignedDistance(X_OL * Eigen::Vector3d(hull.samples.col(s))).distance);
    }
    if (nearest > touch_m) continue;
    const bool held = std::any_of(g.contacts.begin(), g.contacts.end(), [&](const GraspContact& c) {
      return hand.pad(c.pad).link == link;
    });
    EXPECT_TRUE(held) << hand.link(link).name << " touches (" << nearest << " m) without a contact";
  }
}

}  // namespace trigrasp::planning::testing

#pragma once
// Helpers shared by the planning tests: the bundled 8-joint BarrettHand, loaded once, and the
// bitwise comparison of two plans.

#include <gtest/gtest.h>

#include <cstddef>

#include "kinematics/hand_model.h"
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

}  // namespace trigrasp::planning::testing

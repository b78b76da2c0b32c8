// math::Skew against the cross product it represents.

#include "math/skew.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace trigrasp::math {
namespace {

TEST(SkewTest, TimesAVectorIsTheCrossProduct) {
  const Eigen::Vector3d v(0.3, -1.2, 2.5), u(-0.7, 0.4, 1.1);
  // Each entry of [v]x u is a sum of two products with the same factors as v x u: equal to
  // round-off of one addition.
  EXPECT_LT((Skew(v) * u - v.cross(u)).cwiseAbs().maxCoeff(), 1e-15);
  // Antisymmetric, zero diagonal, exactly.
  EXPECT_TRUE((Skew(v) + Skew(v).transpose()).isZero(0));
  // Works on expressions and on other scalar types.
  EXPECT_EQ(Skew(v - u), Skew(Eigen::Vector3d(v - u)));
  const Eigen::Vector3f vf = v.cast<float>();
  EXPECT_EQ(Skew(vf)(0, 1), -vf.z());
}

}  // namespace
}  // namespace trigrasp::math

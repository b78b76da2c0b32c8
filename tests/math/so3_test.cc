// math/so3.h: the SO(3) left Jacobian against finite differences of the exponential map.

#include "math/so3.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace trigrasp::math {
namespace {

Eigen::Matrix3d Expm(const Eigen::Vector3d& v) {
  if (v.norm() == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
}

// Exp(φ + δ) Exp(φ)ᵀ ≈ Exp(J_l δ): central differences of the rotation vector, at a large angle
// and on the series branch (|φ| < 1e-4).
TEST(So3LeftJacobianTest, MatchesTheExponentialMap) {
  for (const Eigen::Vector3d& phi :
       {Eigen::Vector3d(0.3, -0.5, 0.8), Eigen::Vector3d(2e-5, -1e-5, 3e-5)}) {
    const Eigen::Matrix3d Jl = So3LeftJacobian(phi);
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(i);
      const Eigen::AngleAxisd p(Expm(phi + e) * Expm(phi).transpose());
      const Eigen::AngleAxisd m(Expm(phi - e) * Expm(phi).transpose());
      const Eigen::Vector3d fd = (p.angle() * p.axis() - m.angle() * m.axis()) / (2 * h);
      // Central difference: O(h²) truncation, O(1e-16 / h) round-off.
      EXPECT_LT((fd - Jl.col(i)).norm(), 1e-8) << phi.transpose();
    }
  }
}

TEST(So3LeftJacobianTest, IsTheIdentityAtZero) {
  EXPECT_LT((So3LeftJacobian(Eigen::Vector3d::Zero()) - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

}  // namespace
}  // namespace trigrasp::math

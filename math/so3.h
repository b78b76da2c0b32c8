#pragma once
/// @file
/// SO(3) helpers of the wrist parametrisation R = Exp(φ) R0 (kinematics::ApplyWristTwist).

#include <Eigen/Core>
#include <cmath>

#include "math/skew.h"

namespace trigrasp::math {

/// @brief SO(3) left Jacobian J_l(φ): d(Exp(φ) R0)/dφ_i = [J_l(φ) e_i]× Exp(φ) R0, so a point
/// p = Exp(φ) a moves by dp = −[p]× J_l(φ) dφ. Series below |φ| = 1e-4. O(1).
inline Eigen::Matrix3d So3LeftJacobian(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  const Eigen::Matrix3d K = Skew(phi);
  double a, b;  // (1 − cos θ)/θ², (θ − sin θ)/θ³
  if (th < 1e-4) {
    a = 0.5 - th * th / 24.0;
    b = 1.0 / 6.0 - th * th / 120.0;
  } else {
    a = (1.0 - std::cos(th)) / (th * th);
    b = (th - std::sin(th)) / (th * th * th);
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

}  // namespace trigrasp::math

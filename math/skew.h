#pragma once
/// @file
/// Small 3-D helpers shared by every library (header only, no dependency beyond Eigen).

#include <Eigen/Core>

namespace trigrasp::math {

/// @brief The cross-product matrix [v]x of a 3-vector: Skew(v) * u == v.cross(u). O(1).
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 3, 3> Skew(const Eigen::MatrixBase<Derived>& v) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using Scalar = typename Derived::Scalar;
  Eigen::Matrix<Scalar, 3, 3> s;
  s << Scalar(0), -v.z(), v.y(), v.z(), Scalar(0), -v.x(), -v.y(), v.x(), Scalar(0);
  return s;
}

}  // namespace trigrasp::math

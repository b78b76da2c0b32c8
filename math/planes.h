#pragma once
/// @file
/// Facet planes of a convex polytope (header only, no dependency beyond Eigen).

#include <Eigen/Core>
#include <algorithm>
#include <limits>

namespace trigrasp::math {

/// @brief The largest plane value n_f . p + d_f over the columns [n_f; d_f] of `planes` (unit
/// outward normals): the signed distance of p to the polytope when the nearest feature is a facet,
/// a lower bound of it near edges and corners; -infinity for no planes. O(F), allocation-free.
inline double MaxPlaneValue(const Eigen::Matrix4Xd& planes, const Eigen::Vector3d& p) {
  double value = -std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < planes.cols(); ++f) {
    value = std::max(value, planes.col(f).head<3>().dot(p) + planes(3, f));
  }
  return value;
}

/// @brief MaxPlaneValue with an early stop: the same value, unless some plane's value exceeds
/// `stop_above`, in which case the scan stops there (the result then only exceeds it). *face
/// receives the first column attaining the result (-1 for no planes).
inline double MaxPlaneValue(const Eigen::Matrix4Xd& planes, const Eigen::Vector3d& p,
                            double stop_above, int* face) {
  double value = -std::numeric_limits<double>::infinity();
  int arg = -1;
  for (Eigen::Index f = 0; f < planes.cols() && value <= stop_above; ++f) {
    const double v = planes.col(f).head<3>().dot(p) + planes(3, f);
    if (v > value) value = v, arg = static_cast<int>(f);
  }
  *face = arg;
  return value;
}

}  // namespace trigrasp::math

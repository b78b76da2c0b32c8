#pragma once
// Grasps built in code for the quality tests (shared by several test files).

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "quality/contact.h"

namespace trigrasp::quality::testing {

constexpr double kPi = 3.14159265358979323846;

/// Contacts on the equator (z = 0) of a sphere of radius r centred at the origin, at the given
/// azimuths [degrees], normals pointing to the centre.
inline std::vector<Contact> SphereEquator(const std::vector<double>& degrees, double r = 0.035) {
  std::vector<Contact> out;
  for (double deg : degrees) {
    const double a = deg * kPi / 180.0;
    const Eigen::Vector3d p(r * std::cos(a), r * std::sin(a), 0.0);
    out.push_back({p, -p / r});
  }
  return out;
}

/// Pinch on a box with faces y = +-half_y: fingers F1, F2 on the +y face at x = finger_x[0],
/// finger_x[1] pushing -y, thumb on the -y face at x = thumb_x pushing +y (all at z = 0).
inline std::vector<Contact> BoxPinch(double f1_x, double f2_x, double thumb_x, double half_y) {
  return {{Eigen::Vector3d(f1_x, half_y, 0.0), -Eigen::Vector3d::UnitY()},
          {Eigen::Vector3d(f2_x, half_y, 0.0), -Eigen::Vector3d::UnitY()},
          {Eigen::Vector3d(thumb_x, -half_y, 0.0), Eigen::Vector3d::UnitY()}};
}

/// n random contacts on the unit sphere; each normal is the inward radial direction tilted by a
/// random angle up to max_tilt [rad] (so some grasps are force closure, some not).
inline std::vector<Contact> RandomSphereGrasp(std::mt19937_64& rng, int n, double max_tilt) {
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<Contact> out;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p(gauss(rng), gauss(rng), gauss(rng));
    p.normalize();
    Eigen::Vector3d axis(gauss(rng), gauss(rng), gauss(rng));
    axis = axis.cross(p).normalized();
    const double tilt = max_tilt * uni(rng);
    const Eigen::Vector3d n_hat = Eigen::AngleAxisd(tilt, axis) * (-p);
    out.push_back({p, n_hat.normalized()});
  }
  return out;
}

}  // namespace trigrasp::quality::testing

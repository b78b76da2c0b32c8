#pragma once
// Test helper: grasps of a sphere built from the hand's forward kinematics (no planner).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "kinematics/hand_model.h"

namespace trigrasp::physics::testing {

/// A grasp of a sphere whose centre is the object origin.
struct SphereGrasp {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();  ///< Hand frame in the object frame.
  Eigen::VectorXd q;                                       ///< Independent variables.
  Eigen::VectorXd joint_values;  ///< Every movable joint (HandModel::JointValues(q)).
  /// Per closed finger: signed gap between its link hulls and the sphere at the solution [m]
  /// (min over the hull sample points of |p - c| - r; the bisection's residual, >= 0).
  std::vector<double> gap_m;
  /// Per closed finger: the link whose hull touches (index into HandModel::links()).
  std::vector<int> touching_link;
};

/// @brief Places the sphere centre at `c_H` in the hand frame, sets the spread dofs to `spread`,
/// and closes each finger listed in `fingers` (0 = F1, 1 = F2, 2 = F3) by bisection on its
/// proximal angle t (distal = t * distal_ratio, clamped to its limit) until the finger's link
/// hulls first touch the sphere: the gap, the smallest |X_HL s - c| - r over the hulls' sample
/// points s (vertices plus facet samples, kinematics::LinkHull::samples) posed by FK, reaches 0
/// (to 1e-9 m). Fingers not listed stay at 0 (open, straight out). Needs fingers that close with
/// increasing joint values and start outside the sphere.
/// @throws std::invalid_argument if a finger starts inside or never reaches the sphere.
SphereGrasp MakeSphereGrasp(const kinematics::HandModel& hand, double radius,
                            const Eigen::Vector3d& c_H, double spread,
                            const std::vector<int>& fingers, double distal_ratio = 1.0 / 3.0);

}  // namespace trigrasp::physics::testing

#include "tests/physics/sphere_grasp.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"

namespace trigrasp::physics::testing {

SphereGrasp MakeSphereGrasp(const kinematics::HandModel& hand, double radius,
                            const Eigen::Vector3d& c_H, double spread,
                            const std::vector<int>& fingers, double distal_ratio) {
  SphereGrasp g;
  g.X_OH.translation() = -c_H;  // the object origin (sphere centre) sits at c_H in the hand frame
  g.q = Eigen::VectorXd::Zero(hand.num_dofs());
  for (const kinematics::Finger& f : hand.fingers()) {
    if (f.spread_dof >= 0) g.q(f.spread_dof) = spread;
  }
  kinematics::HandData data(hand);
  for (int fi : fingers) {
    const kinematics::Finger& f = hand.fingers().at(fi);
    int closest_link = -1;
    auto gap = [&](double t) {
      g.q(f.proximal_dof) = t;
      if (f.distal_dof != f.proximal_dof) {
        g.q(f.distal_dof) = std::min(t * distal_ratio, hand.q_upper()(f.distal_dof));
      }
      kinematics::ForwardKinematics(hand, g.q, &data, kinematics::FkLevel::kPoses);
      double best = std::numeric_limits<double>::infinity();
      for (int link : f.links) {
        const kinematics::LinkHull& hull = hand.link(link).hull;
        for (int s = 0; s < hull.samples.cols(); ++s) {
          const double d = (data.X_HL[link] * hull.samples.col(s) - c_H).norm() - radius;
          if (d < best) {
            best = d;
            closest_link = link;
          }
        }
      }
      return best;
    };
    // Scan for the first sign change of the gap, then bisect.
    const double t_max = hand.q_upper()(f.proximal_dof);
    double lo = 0, hi = -1;
    if (gap(0) <= 0) throw std::invalid_argument("finger starts inside the sphere");
    for (double t = 0.01; t <= t_max; t += 0.01) {
      if (gap(t) <= 0) {
        hi = t;
        break;
      }
      lo = t;
    }
    if (hi < 0) throw std::invalid_argument("finger never reaches the sphere");
    for (int it = 0; it < 80 && hi - lo > 1e-13; ++it) {
      const double mid = 0.5 * (lo + hi);
      (gap(mid) > 0 ? lo : hi) = mid;
    }
    g.gap_m.push_back(gap(lo));
    g.touching_link.push_back(closest_link);
  }
  g.joint_values = hand.JointValues(g.q);
  return g;
}

}  // namespace trigrasp::physics::testing

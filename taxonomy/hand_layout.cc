#include "taxonomy/hand_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_geometry.h"

namespace trigrasp::taxonomy {
namespace {

using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
// Spread sweep: fractions of the spread joints' travel, and of the flex joints' remaining travel
// towards closed from the pinch preshape.
constexpr int kSpreadSteps = 8;
constexpr std::array<double, 4> kFlexSteps = {0.0, 0.25, 0.5, 0.75};
// A pinch keeps both fingers closing within this of the thumb's direction (45 degrees towards
// the hand's axis, 30 away from it), and their tip links this far apart [m].
constexpr double kPinchAngleIn = kPi / 4, kPinchAngleOut = kPi / 6, kTipClearance = 1e-3;

// Half the extent of a link's hull along unit direction u (hand frame, posed by data).
double HalfWidth(const kinematics::HandModel& hand, const kinematics::HandData& data, int link,
                 const Vector3d& u) {
  const kinematics::LinkHull& hull = hand.link(link).hull;
  if (hull.empty()) return 0;
  const Vector3d u_L = data.X_HL[link].linear().transpose() * u;
  const Eigen::VectorXd s = u_L.transpose() * hull.vertices;
  return 0.5 * (s.maxCoeff() - s.minCoeff());
}

}  // namespace

Eigen::VectorXd NominalJoints(const kinematics::HandModel& hand, GraspType type) {
  return hand.preshape(GraspTypeName(type)).q;
}

HandLayout ComputeHandLayout(const kinematics::HandModel& hand) {
  HandLayout layout;
  kinematics::HandData data(hand);
  const int f1 = hand.pair()[0], f2 = hand.pair()[1], f3 = hand.thumb();
  const kinematics::Finger& F1 = hand.fingers()[f1];
  const kinematics::Finger& F2 = hand.fingers()[f2];
  const int tip1 = F1.tip_pad, tip2 = F2.tip_pad, tip3 = hand.fingers()[f3].tip_pad;

  // Handedness from the finger bases, the reach from the thumb's length, at the reference pose.
  kinematics::ForwardKinematics(hand, hand.q_reference(), &data, kinematics::FkLevel::kPoses);
  const Vector3d b1 = kinematics::FingerBase(hand, data, f1);
  const Vector3d b2 = kinematics::FingerBase(hand, data, f2);
  const Vector3d b3 = kinematics::FingerBase(hand, data, f3);
  layout.mirrored = (b2 - b1).cross(b3 - 0.5 * (b1 + b2)).dot(hand.approach()) < 0;
  // Reach: the straight thumb's length from its first flex joint, times 0.65.
  layout.max_depth = 0.65 * (data.pads[tip3].p_HP - b3).norm();

  const Eigen::VectorXd q_pinch = NominalJoints(hand, GraspType::kPinch);
  kinematics::ForwardKinematics(hand, q_pinch, &data, kinematics::FkLevel::kPoses);
  layout.finger_separation = (data.pads[tip1].p_HP - data.pads[tip2].p_HP).norm();
  const double pinch_angle = 0.5 * (kinematics::PairFingerSpreadAngle(hand, data, f1) +
                                    kinematics::PairFingerSpreadAngle(hand, data, f2));
  const Vector3d p_palm = hand.pad(kinematics::PadId::kPalm).p_LP;  // root link: frame H
  for (GraspType type : {GraspType::kPinch, GraspType::kThumbSupportedPinch, GraspType::kSpherical,
                         GraspType::kPalmSupportedPinch}) {
    kinematics::ForwardKinematics(hand, NominalJoints(hand, type), &data,
                                  kinematics::FkLevel::kPoses);
    double h = 0;
    for (int tip : {tip1, tip2, tip3}) h += (data.pads[tip].p_HP - p_palm).dot(hand.approach()) / 3;
    layout.tip_height[static_cast<int>(type)] = std::max(0.0, h);
  }
  // Closing from the spherical preshape: pair separation against the tips' radius.
  const Eigen::VectorXd q_sph = NominalJoints(hand, GraspType::kSpherical);
  std::array<std::pair<double, double>, HandLayout::kClosingSamples> closing;
  for (int k = 0; k < HandLayout::kClosingSamples; ++k) {
    Eigen::VectorXd q = q_sph;
    const double t = static_cast<double>(k) / (HandLayout::kClosingSamples - 1);
    for (int d = 0; d < hand.num_dofs(); ++d) {
      const int sign = hand.dof_closing_sign(d);
      const double end = sign > 0 ? hand.q_upper()[d] : hand.q_lower()[d];
      if (sign != 0 && std::isfinite(end)) q[d] += t * (end - q[d]);
    }
    kinematics::ForwardKinematics(hand, q, &data, kinematics::FkLevel::kPoses);
    const Vector3d& t1 = data.pads[tip1].p_HP;
    const Vector3d& t2 = data.pads[tip2].p_HP;
    const Vector3d c = (t1 + t2 + data.pads[tip3].p_HP) / 3;
    auto radial = [&](const Vector3d& p) {
      const Vector3d v = p - c;
      return (v - hand.approach() * hand.approach().dot(v)).norm();
    };
    closing[k] = {0.5 * (radial(t1) + radial(t2)), (t1 - t2).norm()};
  }
  std::sort(closing.begin(), closing.end());
  for (int k = 0; k < HandLayout::kClosingSamples; ++k) {
    layout.spherical_radius[k] = closing[k].first;
    layout.spherical_separation[k] = closing[k].second;
  }

  // Sweep the pair's spread joints (together, by fractions of their travel) and flexion.
  layout.pair_spreads = F1.spread_dof >= 0 && F2.spread_dof >= 0;
  layout.min_finger_separation = layout.finger_separation;
  std::array<double, 2> lo = {kPi, kPi}, hi = {-kPi, -kPi};
  std::vector<int> flex;  // the pair's flex dofs
  for (const kinematics::Finger* f : {&F1, &F2}) {
    for (int d : f->dofs) {
      if (hand.dof_closing_sign(d) != 0 && !hand.is_spread_dof(d)) flex.push_back(d);
    }
  }
  Eigen::VectorXd q = q_pinch, qq = q_pinch;
  for (int u = 0; u <= kSpreadSteps; ++u) {
    for (int d : {F1.spread_dof, F2.spread_dof}) {
      if (d < 0) continue;
      const double a = std::max(hand.q_lower()[d], -kPi), b = std::min(hand.q_upper()[d], kPi);
      q[d] = a + (b - a) * u / kSpreadSteps;
    }
    for (double t : kFlexSteps) {
      qq = q;
      for (int d : flex) {
        const double end = hand.dof_closing_sign(d) > 0 ? hand.q_upper()[d] : hand.q_lower()[d];
        if (std::isfinite(end)) qq[d] = q[d] + t * (end - q[d]);
      }
      kinematics::ForwardKinematics(hand, qq, &data, kinematics::FkLevel::kPoses);
      const std::array<double, 2> angle = {kinematics::PairFingerSpreadAngle(hand, data, f1),
                                           kinematics::PairFingerSpreadAngle(hand, data, f2)};
      for (int k = 0; k < 2; ++k)
        lo[k] = std::min(lo[k], angle[k]), hi[k] = std::max(hi[k], angle[k]);
      const bool pinch = std::all_of(angle.begin(), angle.end(), [](double x) {
        return x >= -kPinchAngleOut && x <= kPinchAngleIn;
      });
      const Vector3d delta = data.pads[tip1].p_HP - data.pads[tip2].p_HP;
      const double dist = delta.norm();
      if (!pinch || !(dist > 0)) continue;
      const Vector3d u_hat = delta / dist;
      const double room = HalfWidth(hand, data, hand.pad(tip1).link, u_hat) +
                          HalfWidth(hand, data, hand.pad(tip2).link, u_hat) + kTipClearance;
      if (dist >= room) layout.min_finger_separation = std::min(layout.min_finger_separation, dist);
    }
  }
  if (layout.pair_spreads) {
    layout.spread_angle_lower = std::max(lo[0], lo[1]);
    layout.spread_angle_upper = std::min(hi[0], hi[1]);
  } else {
    layout.spread_angle_lower = layout.spread_angle_upper = pinch_angle;
  }
  return layout;
}

}  // namespace trigrasp::taxonomy

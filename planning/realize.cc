#include "planning/realize.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_collision.h"

namespace trigrasp::planning {
namespace {

// The closing direction of a flex joint's dof: +1 when raising the dof closes the finger.
int ClosingDirection(const kinematics::HandModel& hand, const kinematics::Finger& finger, int k) {
  const int j = finger.flex_joints[k];
  return hand.joint_multiplier()[j] > 0 ? finger.closing_signs[k] : -finger.closing_signs[k];
}

// Which links `dof` moves: those whose joint follows it, and their descendants (links are
// stored parents first).
void MovedLinks(const kinematics::HandModel& hand, int dof, std::vector<char>* moved) {
  const std::vector<kinematics::Link>& links = hand.links();
  moved->assign(links.size(), 0);
  for (std::size_t l = 0; l < links.size(); ++l) {
    const int j = links[l].joint;
    const bool driven = j >= 0 && hand.joint_dof()[j] == dof && hand.joint_multiplier()[j] != 0;
    (*moved)[l] = driven || (links[l].parent >= 0 && (*moved)[links[l].parent]);
  }
}

// A bound on how fast any hull point of link `l` moves per unit of `dof` [m/rad or m/m]: the sum
// over the joints on its path that follow the dof of |multiplier| x (prismatic: 1; revolute: the
// farthest point of the link's bounding sphere from the joint's axis point).
double SpeedBound(const kinematics::HandModel& hand, const kinematics::HandData& data, int dof,
                  int l) {
  const kinematics::LinkHull& hull = hand.link(l).hull;
  const Eigen::Vector3d c = data.X_HL[l] * hull.center;
  double speed = 0;
  for (int a = l; a >= 0; a = hand.link(a).parent) {
    const int j = hand.link(a).joint;
    if (j < 0 || hand.joint_dof()[j] != dof || hand.joint_multiplier()[j] == 0) continue;
    const double reach = hand.link(a).joint_type == kinematics::JointType::kPrismatic
                             ? 1.0
                             : (c - data.origin_H[j]).norm() + hull.radius;
    speed += std::abs(hand.joint_multiplier()[j]) * reach;
  }
  return speed;
}

}  // namespace

IkSeed MakeIkSeed(const kinematics::HandModel& hand, const taxonomy::Preform& preform,
                  const taxonomy::PreformContacts& contacts, kinematics::HandData* scratch) {
  IkSeed seed;
  seed.q = taxonomy::NominalJoints(hand, preform.type());
  kinematics::ForwardKinematics(hand, seed.q, scratch, kinematics::FkLevel::kPoses);
  std::array<Eigen::Vector3d, 5> nominal;
  int n = 0;
  for (int i = 0; i < contacts.count; ++i) {
    nominal[n++] = scratch->pads[static_cast<int>(contacts.contacts[i].ray.pad)].p_HP;
  }
  nominal[n++] = scratch->pads[static_cast<int>(kinematics::PadId::kPalm)].p_HP;
  seed.X_OH = taxonomy::Preform::SeedWristPose(contacts, nominal, n);
  return seed;
}

PlannedGrasp RealizeGrasp(const kinematics::HandModel& hand, const taxonomy::Preform& preform,
                          const taxonomy::PreformVector& theta,
                          const taxonomy::PreformContacts& contacts, const RealizeOptions& options,
                          kinematics::HandData* scratch, kinematics::IkResult* ik) {
  const IkSeed seed = MakeIkSeed(hand, preform, contacts, scratch);
  std::vector<kinematics::IkTarget> targets;
  targets.reserve(contacts.count);
  for (int i = 0; i < contacts.count; ++i) {
    kinematics::IkTarget t;
    t.pad = contacts.contacts[i].ray.pad;
    t.p_O = contacts.contacts[i].contact.p_OC;
    if (options.match_normals) t.n_O = contacts.contacts[i].contact.nhat_OC;
    targets.push_back(t);
  }
  *ik = kinematics::SolveIk(hand, targets, seed.X_OH, seed.q, options.ik, scratch);
  if (options.match_normals) {
    // Stage 2: positions only, from the normal-aligned solution (the pads keep facing the
    // contacts, and the points are met exactly where the normals alone could not all be met).
    for (kinematics::IkTarget& t : targets) t.n_O.reset();
    const int iterations = ik->iterations;
    *ik = kinematics::SolveIk(hand, targets, ik->X_OH, ik->q, options.ik, scratch);
    ik->iterations += iterations;
  }
  // Touch refinement: a pad whose link is tilted against the surface touches with another
  // point (LinkTouchPoint, e.g. the fingertip corner). Move each pad target by the error between
  // that touch point and the contact, so the link's touching point lands on the contact.
  for (int round = 0; round < options.touch_rounds; ++round) {
    kinematics::ForwardKinematics(hand, ik->q, scratch, kinematics::FkLevel::kPoses);
    double worst = 0;
    for (int i = 0; i < contacts.count; ++i) {
      // The palm is wide and flat: it keeps its pad on the contact (IK aligned its normal).
      if (targets[i].pad == kinematics::PadId::kPalm) continue;
      const quality::Contact& c = contacts.contacts[i].contact;
      const Eigen::Vector3d touch =
          LinkTouchPoint(hand, *scratch, ik->X_OH, targets[i].pad, c.p_OC, c.nhat_OC);
      const Eigen::Vector3d pad_O = ik->X_OH * scratch->pads[static_cast<int>(targets[i].pad)].p_HP;
      const Eigen::Vector3d error = c.p_OC - touch;
      worst = std::max(worst, error.norm());
      targets[i].p_O = pad_O + error;
    }
    if (worst <= options.touch_tolerance_m) break;
    const int iterations = ik->iterations;
    *ik = kinematics::SolveIk(hand, targets, ik->X_OH, ik->q, options.ik, scratch);
    ik->iterations += iterations;
  }

  PlannedGrasp g;
  g.type = preform.type();
  g.preform = preform.Describe(theta);
  g.X_OH = ik->X_OH;
  g.q = ik->q;
  g.contacts.reserve(contacts.count);
  for (int i = 0; i < contacts.count; ++i) {
    const kinematics::PadId pad = contacts.contacts[i].ray.pad;
    GraspContact c;
    c.pad = pad;
    c.finger = std::string(hand.PadFingerName(pad));
    c.link = hand.pad(pad).link_name;
    c.p_OC = contacts.contacts[i].contact.p_OC;
    c.nhat_OC = contacts.contacts[i].contact.nhat_OC;
    g.contacts.push_back(std::move(c));
  }
  g.max_reach_error_m = ik->max_residual_m;
  return g;
}

bool RealizesByClosing(const taxonomy::Preform& preform) {
  for (int i = 0; i < preform.num_contacts(); ++i) {
    if (preform.pad(i) == kinematics::PadId::kPalm) return true;
  }
  return false;
}

Eigen::VectorXd CloseFingers(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                             const kinematics::SelfCollisionChecker* self,
                             const Eigen::Isometry3d& X_OH, Eigen::VectorXd q,
                             const RealizeOptions& options, kinematics::HandData* scratch) {
  const double tol = options.close_tolerance_m;
  kinematics::HandObjectOptions hoo;
  // Farther links and sample groups give a cheap lower bound, all conservative advancement needs.
  hoo.cutoff_m = std::max(10 * tol, 1e-3);
  std::vector<char> moved;
  std::vector<char> done(hand.num_dofs(), 0);
  std::vector<kinematics::LinkDistance> pairs;
  for (const kinematics::Finger& finger : hand.fingers()) {
    for (std::size_t k = 0; k < finger.flex_joints.size(); ++k) {
      const int j = finger.flex_joints[k];
      const int dof = hand.joint_dof()[j];
      if (hand.joint_multiplier()[j] == 0 || done[dof]) continue;
      done[dof] = 1;
      const int dir = ClosingDirection(hand, finger, static_cast<int>(k));
      const double limit = dir > 0 ? hand.q_upper()[dof] : hand.q_lower()[dof];
      MovedLinks(hand, dof, &moved);
      for (int step = 0; step < options.close_max_steps; ++step) {
        if (options.stop && options.stop()) return q;
        kinematics::ForwardKinematics(hand, q, scratch, kinematics::FkLevel::kPoses);
        // The step no moved link can close its distance in: min over links of d / speed.
        double d = std::numeric_limits<double>::infinity();
        double delta = std::numeric_limits<double>::infinity();
        double fastest = 0;
        for (int l = 0; l < hand.num_links(); ++l) {
          if (!moved[l] || hand.link(l).hull.empty()) continue;
          const double dl =
              kinematics::LinkObjectDistance(hand, *scratch, X_OH, object, l, hoo).distance;
          d = std::min(d, dl);
          const double speed = SpeedBound(hand, *scratch, dof, l);
          fastest = std::max(fastest, speed);
          if (speed > 0) delta = std::min(delta, (dl - 0.5 * tol) / speed);
        }
        if (self != nullptr && fastest > 0) {
          // Pairs farther apart than the checker's cutoff are not reported: no two links may
          // approach each other by more than that in one step.
          delta = std::min(delta, self->cutoff_m() / (2 * fastest));
          self->Distances(*scratch, &pairs);
          for (const kinematics::LinkDistance& p : pairs) {
            if (!moved[p.link] && !moved[p.other_link]) continue;
            d = std::min(d, p.distance);
            const double speed =
                (moved[p.link] ? SpeedBound(hand, *scratch, dof, p.link) : 0) +
                (moved[p.other_link] ? SpeedBound(hand, *scratch, dof, p.other_link) : 0);
            delta = std::min(delta, (p.distance - 0.5 * tol) / speed);
          }
        }
        const double left = dir * (limit - q[dof]);
        if (!(d > tol) || left <= 0) break;
        q[dof] += dir * std::min(delta, left);
      }
    }
  }
  return q;
}

PlannedGrasp RealizeByClosing(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                              const kinematics::SelfCollisionChecker* self,
                              const taxonomy::Preform& preform,
                              const taxonomy::PreformVector& theta,
                              const taxonomy::PreformContacts& contacts,
                              const RealizeOptions& options, const AcceptanceOptions& acceptance,
                              kinematics::HandData* scratch, kinematics::IkResult* ik) {
  const IkSeed seed = MakeIkSeed(hand, preform, contacts, scratch);
  std::vector<kinematics::IkTarget> targets;
  targets.reserve(contacts.count);
  int palm = -1;
  for (int i = 0; i < contacts.count; ++i) {
    kinematics::IkTarget t;
    t.pad = contacts.contacts[i].ray.pad;
    t.p_O = contacts.contacts[i].contact.p_OC;
    if (t.pad == kinematics::PadId::kPalm) {
      t.n_O = contacts.contacts[i].contact.nhat_OC;
      palm = i;
    }
    targets.push_back(t);
  }
  if (palm < 0) throw std::invalid_argument("RealizeByClosing: the preform has no palm contact");
  *ik = kinematics::SolveIk(hand, targets, seed.X_OH, seed.q, options.ik, scratch);

  // The palm pad exactly on its contact, facing it; the turn about the normal stays IK's.
  Eigen::VectorXd q = ik->q;
  kinematics::ForwardKinematics(hand, q, scratch, kinematics::FkLevel::kPoses);
  const kinematics::PadKinematics& pad = scratch->pads[static_cast<int>(kinematics::PadId::kPalm)];
  const quality::Contact& c = contacts.contacts[palm].contact;
  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(ik->X_OH.linear() * pad.nhat_HP, c.nhat_OC)
          .toRotationMatrix() *
      ik->X_OH.linear();
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.linear() = R;
  X_OH.translation() = c.p_OC - R * pad.p_HP;

  // Open every flex dof, then close the fingers until they touch.
  for (const kinematics::Finger& finger : hand.fingers()) {
    for (std::size_t k = 0; k < finger.flex_joints.size(); ++k) {
      const int j = finger.flex_joints[k];
      if (hand.joint_multiplier()[j] == 0) continue;
      const int dof = hand.joint_dof()[j];
      q[dof] = ClosingDirection(hand, finger, static_cast<int>(k)) > 0 ? hand.q_lower()[dof]
                                                                       : hand.q_upper()[dof];
    }
  }
  // The links the closing does not move (the palm, knuckles on a spread joint) can dip into the
  // object around the contact: a flat palm on an interpolated normal, a knuckle standing above
  // the palm on a flat face. Back the hand off along the normal until they are clear; the palm
  // keeps its planned contact, so acceptance measures how far it then is from it.
  std::vector<char> closing(hand.num_links(), 0), moved;
  for (const kinematics::Finger& finger : hand.fingers()) {
    for (const int j : finger.flex_joints) {
      if (hand.joint_multiplier()[j] == 0) continue;
      MovedLinks(hand, hand.joint_dof()[j], &moved);
      for (int l = 0; l < hand.num_links(); ++l) closing[l] = closing[l] || moved[l];
    }
  }
  kinematics::ForwardKinematics(hand, q, scratch, kinematics::FkLevel::kPoses);
  const kinematics::HandObjectOptions hoo;
  for (int round = 0; round < 4; ++round) {
    double d = std::numeric_limits<double>::infinity();
    for (int l = 0; l < hand.num_links(); ++l) {
      if (closing[l] || hand.link(l).hull.empty()) continue;
      d = std::min(d,
                   kinematics::LinkObjectDistance(hand, *scratch, X_OH, object, l, hoo).distance);
    }
    if (!(d < -0.5 * options.close_tolerance_m)) break;
    X_OH.translation() -= c.nhat_OC * (0.5 * options.close_tolerance_m - d);
  }
  q = CloseFingers(object, hand, self, X_OH, q, options, scratch);

  PlannedGrasp g;
  g.type = preform.type();
  g.preform = preform.Describe(theta);
  g.X_OH = X_OH;
  g.q = q;
  GraspContact pc;
  pc.pad = kinematics::PadId::kPalm;
  pc.finger = std::string(hand.PadFingerName(pc.pad));
  pc.link = hand.pad(pc.pad).link_name;
  pc.p_OC = c.p_OC;
  pc.nhat_OC = c.nhat_OC;
  g.contacts.push_back(std::move(pc));
  AddTouchingContacts(object, hand, acceptance, &g, scratch);
  g.max_reach_error_m = 0;
  return g;
}

quality::RayShootingResult ShootGraspContacts(const PlannedGrasp& grasp,
                                              const quality::QualityOptions& options,
                                              const quality::WrenchFrame& frame,
                                              quality::RayShootingWorkspace* workspace) {
  std::array<quality::Contact, quality::kMaxContacts> cs;
  const int n = std::min(
      {static_cast<int>(grasp.contacts.size()), workspace->max_contacts(), quality::kMaxContacts});
  if (n < 2) return {};
  for (int i = 0; i < n; ++i) cs[i] = {grasp.contacts[i].p_OC, grasp.contacts[i].nhat_OC};
  return quality::RayShoot(cs.data(), n, options, frame, workspace);
}

}  // namespace trigrasp::planning

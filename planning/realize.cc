#include "planning/realize.h"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "kinematics/forward_kinematics.h"

namespace trigrasp::planning {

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

}  // namespace trigrasp::planning

#include "taxonomy/realize.h"

#include <array>
#include <string>
#include <vector>

#include "kinematics/forward_kinematics.h"

namespace trigrasp::taxonomy {

IkSeed MakeIkSeed(const kinematics::HandModel& hand, const Preform& preform,
                  const PreformContacts& contacts, kinematics::HandData* scratch) {
  IkSeed seed;
  seed.q = NominalJoints(hand, preform.type());
  kinematics::ForwardKinematics(hand, seed.q, scratch, kinematics::FkLevel::kPoses);
  std::array<Eigen::Vector3d, 5> nominal;
  int n = 0;
  for (int i = 0; i < contacts.count; ++i) {
    nominal[n++] = scratch->pads[static_cast<int>(contacts.contacts[i].ray.pad)].p_HP;
  }
  nominal[n++] = scratch->pads[static_cast<int>(kinematics::PadId::kPalm)].p_HP;
  seed.X_OH = Preform::SeedWristPose(contacts, nominal, n);
  return seed;
}

PlannedGrasp RealizeGrasp(const kinematics::HandModel& hand, const Preform& preform,
                          const PreformVector& theta, const PreformContacts& contacts,
                          const RealizeOptions& options, kinematics::HandData* scratch,
                          kinematics::IkResult* ik) {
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
    c.finger = std::string(kinematics::PadFinger(pad));
    c.link = hand.pad(pad).link_name;
    c.p_OC = contacts.contacts[i].contact.p_OC;
    c.nhat_OC = contacts.contacts[i].contact.nhat_OC;
    g.contacts.push_back(std::move(c));
  }
  g.max_reach_error_m = ik->max_residual_m;
  return g;
}

}  // namespace trigrasp::taxonomy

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

// CloseFingers' measure of one closing dof at q: the smallest distance d of a link the dof moves
// to the object or (with `self`) to a link of another finger or the palm, and the conservative
// step: the dof's travel within which no moved link can close d - tol / 2 (a distance over a bound
// on the speed of the link's farthest point). Holds the per-dof link set and per-query buffers.
class ClosingMeasure {
 public:
  struct Result {
    double d = std::numeric_limits<double>::infinity();
    double safe_step = std::numeric_limits<double>::infinity();
    double fastest = 0;  // the largest speed bound of a moved link [m/rad or m/m]
  };

  ClosingMeasure(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                 const kinematics::SelfCollisionChecker* self, const Eigen::Isometry3d& X_OH,
                 double tol, kinematics::HandData* scratch)
      : object_(object), hand_(hand), self_(self), X_OH_(X_OH), tol_(tol), scratch_(scratch) {
    // Farther links and sample groups give a cheap lower bound, all conservative advancement
    // needs; below it distances are exact (self-collision pairs are exact below the checker's
    // own, larger cutoff).
    options_.cutoff_m = std::max(10 * tol, 1e-3);
    exact_below_m_ =
        self == nullptr ? options_.cutoff_m : std::min(options_.cutoff_m, self->cutoff_m());
    speed_.assign(hand.num_links(), 0.0);
    bounds_.resize(hand.num_links());
  }

  void SetDof(int dof) {
    dof_ = dof;
    MovedLinks(hand_, dof, &moved_);
    // The previous dof moved the links since their bounds were taken.
    for (kinematics::GroupBounds& b : bounds_) b.bound.clear();
    last_q_ = std::numeric_limits<double>::quiet_NaN();
  }

  // Distances below this are exact minima (above it they may be lower bounds) [m].
  double exact_below_m() const { return exact_below_m_; }

  Result At(const Eigen::VectorXd& q) {
    kinematics::ForwardKinematics(hand_, q, scratch_, kinematics::FkLevel::kPoses);
    Result r;
    double& fastest = r.fastest;
    // Group bounds carry over from the last measure of this dof, less the links' travel since.
    const double travel = std::isnan(last_q_) ? 0 : std::abs(q[dof_] - last_q_);
    last_q_ = q[dof_];
    for (int l = 0; l < hand_.num_links(); ++l) {
      const double speed_before = speed_[l];
      speed_[l] = 0;
      if (!moved_[l] || hand_.link(l).hull.empty()) continue;
      speed_[l] = SpeedBound(hand_, *scratch_, dof_, l);
      bounds_[l].Moved(std::max(speed_before, speed_[l]) * travel);
      const double dl =
          kinematics::LinkObjectDistance(hand_, *scratch_, X_OH_, object_, l, options_, &bounds_[l])
              .distance;
      r.d = std::min(r.d, dl);
      fastest = std::max(fastest, speed_[l]);
      if (speed_[l] > 0) r.safe_step = std::min(r.safe_step, (dl - 0.5 * tol_) / speed_[l]);
    }
    if (self_ != nullptr && fastest > 0) {
      // Every pair with a moved link: exact near, its bounding-sphere gap (a lower bound) far.
      self_->BoundedDistances(*scratch_, moved_, &pairs_);
      for (const kinematics::LinkDistance& p : pairs_) {
        const double speed = speed_[p.link] + speed_[p.other_link];
        if (speed <= 0) continue;  // a moved link without a hull
        r.d = std::min(r.d, p.distance);
        r.safe_step = std::min(r.safe_step, (p.distance - 0.5 * tol_) / speed);
      }
    }
    return r;
  }

 private:
  const meshes::ObjectModel& object_;
  const kinematics::HandModel& hand_;
  const kinematics::SelfCollisionChecker* self_;
  const Eigen::Isometry3d X_OH_;
  const double tol_;
  kinematics::HandData* scratch_;
  kinematics::HandObjectOptions options_;
  double exact_below_m_ = 0;
  int dof_ = -1;
  std::vector<char> moved_;
  std::vector<double> speed_;
  std::vector<kinematics::GroupBounds> bounds_;  // per link, for the current dof
  double last_q_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<kinematics::LinkDistance> pairs_;
};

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

bool FingersOnlyWrap(const kinematics::HandModel& hand) {
  // Asked for every sample: count the dofs that drive a joint without allocating.
  int dofs = 0;
  for (int dof = 0; dof < hand.num_dofs(); ++dof) {
    for (std::size_t j = 0; j < hand.joint_dof().size(); ++j) {
      if (hand.joint_dof()[j] == dof && hand.joint_multiplier()[j] != 0) {
        ++dofs;
        break;
      }
    }
  }
  // Three pad positions are nine equations; the wrist brings six unknowns.
  return dofs + 6 <= 3 * 3;
}

bool RealizesByClosing(const kinematics::HandModel& hand, const taxonomy::Preform& preform) {
  for (int i = 0; i < preform.num_contacts(); ++i) {
    if (preform.pad(i) == kinematics::PadId::kPalm) return true;
  }
  return FingersOnlyWrap(hand);
}

Eigen::VectorXd CloseFingers(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                             const kinematics::SelfCollisionChecker* self,
                             const Eigen::Isometry3d& X_OH, Eigen::VectorXd q,
                             const RealizeOptions& options, kinematics::HandData* scratch) {
  const double tol = options.close_tolerance_m;
  ClosingMeasure measure(object, hand, self, X_OH, tol, scratch);
  std::vector<char> done(hand.num_dofs(), 0);
  for (const kinematics::Finger& finger : hand.fingers()) {
    for (std::size_t k = 0; k < finger.flex_joints.size(); ++k) {
      const int j = finger.flex_joints[k];
      const int dof = hand.joint_dof()[j];
      if (hand.joint_multiplier()[j] == 0 || done[dof]) continue;
      done[dof] = 1;
      const int dir = ClosingDirection(hand, finger, static_cast<int>(k));
      const double span = dir * ((dir > 0 ? hand.q_upper()[dof] : hand.q_lower()[dof]) - q[dof]);
      const double q0 = q[dof];
      measure.SetDof(dof);
      // Progress t along the closing direction; (t_prev, d_prev) the previous accepted measure
      // and (t_over, d_over) the nearest known overshoot (a link penetrates), when there is one.
      double t = 0, t_prev = 0, d_prev = 0, t_over = 0, d_over = 0;
      bool has_prev = false, has_over = false;
      ClosingMeasure::Result m = measure.At(q);
      for (int step = 0; step < options.close_max_steps; ++step) {
        if (options.stop && options.stop()) return q;
        if (!(m.d > tol) || span - t <= 0) break;
        // The conservative step alone crawls wherever its speed bound (the farthest point's)
        // exceeds the true approach speed: a finger sweeping past the palm it is hinged on, the
        // tail of an approach. A step may go up to options.close_overshoot_m of travel beyond it;
        // one that ends with a link inside the object or another link is rejected and brackets
        // the touch, and no link can pass through a link or wall thicker than that overshoot.
        // Within the bound, a secant through two exact measures (the previous step, or the
        // overshoot) aims at tol / 2.
        const double exact = measure.exact_below_m();
        double target, longest;
        if (has_over) {
          // Regula falsi between the last accepted step and the overshoot, when both measures
          // are exact; bisection otherwise.
          longest = t_over - t;
          target = m.d < exact && d_over > -exact
                       ? (m.d - 0.5 * tol) * (t_over - t) / (m.d - d_over)
                       : 0.5 * (t_over - t);
        } else {
          longest = m.safe_step + (m.fastest > 0 ? options.close_overshoot_m / m.fastest : 0);
          target = longest;
          if (m.d < exact && has_prev && d_prev < exact && d_prev > m.d) {
            target = (m.d - 0.5 * tol) * (t - t_prev) / (d_prev - m.d);
          }
        }
        double delta = std::clamp(target, m.safe_step, std::max(m.safe_step, longest));
        delta = std::min(delta, span - t);
        q[dof] = q0 + dir * (t + delta);
        const ClosingMeasure::Result next = measure.At(q);
        if (next.d >= 0 || delta <= m.safe_step) {
          has_prev = true, t_prev = t, d_prev = m.d;
          t += delta;
          m = next;
        } else {
          has_over = true, t_over = t + delta, d_over = next.d;
          q[dof] = q0 + dir * t;
        }
      }
      q[dof] = q0 + dir * t;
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
  *ik = kinematics::SolveIk(hand, targets, seed.X_OH, seed.q, options.ik, scratch);

  // The palm pad exactly on its contact, facing it; the turn about the normal stays IK's. Without
  // a palm contact the wrist stays where IK put it.
  Eigen::VectorXd q = ik->q;
  Eigen::Isometry3d X_OH = ik->X_OH;
  kinematics::ForwardKinematics(hand, q, scratch, kinematics::FkLevel::kPoses);
  const kinematics::PadKinematics& pad = scratch->pads[static_cast<int>(kinematics::PadId::kPalm)];
  // The palm's normal in O (towards the object): the back-off below moves against it.
  Eigen::Vector3d n_O = X_OH.linear() * pad.nhat_HP;
  if (palm >= 0) {
    const quality::Contact& c = contacts.contacts[palm].contact;
    X_OH.linear() =
        Eigen::Quaterniond::FromTwoVectors(n_O, c.nhat_OC).toRotationMatrix() * ik->X_OH.linear();
    X_OH.translation() = c.p_OC - X_OH.linear() * pad.p_HP;
    n_O = c.nhat_OC;
  }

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
  // the palm on a flat face. Back the hand off along the palm normal until they are clear; a palm
  // contact stays planned, so acceptance measures how far the palm then is from it. Without a
  // palm contact every link must come clear: the fingers then close from outside the object.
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
      // Without a palm contact to keep, the opened fingers must clear the object too.
      if ((palm >= 0 && closing[l]) || hand.link(l).hull.empty()) continue;
      d = std::min(d,
                   kinematics::LinkObjectDistance(hand, *scratch, X_OH, object, l, hoo).distance);
    }
    if (!(d < -0.5 * options.close_tolerance_m)) break;
    X_OH.translation() -= n_O * (0.5 * options.close_tolerance_m - d);
  }
  q = CloseFingers(object, hand, self, X_OH, q, options, scratch);

  PlannedGrasp g;
  g.type = preform.type();
  g.preform = preform.Describe(theta);
  g.X_OH = X_OH;
  g.q = q;
  if (palm >= 0) {
    GraspContact pc;
    pc.pad = kinematics::PadId::kPalm;
    pc.finger = std::string(hand.PadFingerName(pc.pad));
    pc.link = hand.pad(pc.pad).link_name;
    pc.p_OC = contacts.contacts[palm].contact.p_OC;
    pc.nhat_OC = contacts.contacts[palm].contact.nhat_OC;
    g.contacts.push_back(std::move(pc));
  }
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

ScoredSample SampleScore(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                         const kinematics::SelfCollisionChecker& self,
                         const taxonomy::Preform& preform, const taxonomy::PreformVector& theta,
                         const taxonomy::PreformContacts& contacts, const RealizeOptions& realize,
                         const AcceptanceOptions& acceptance,
                         const quality::QualityOptions& quality, const quality::WrenchFrame& frame,
                         quality::RayShootingWorkspace* workspace, kinematics::HandData* scratch) {
  ScoredSample s;
  if (RealizesByClosing(hand, preform)) {
    s.closed = RealizeByClosing(object, hand, &self, preform, theta, contacts, realize, acceptance,
                                scratch, &s.ik);
    s.rs = ShootGraspContacts(*s.closed, quality, frame, workspace);
  } else {
    std::array<quality::Contact, taxonomy::kMaxPreformContacts> cs;
    for (int i = 0; i < contacts.count; ++i) cs[i] = contacts.contacts[i].contact;
    s.rs = quality::RayShoot(cs.data(), contacts.count, quality, frame, workspace);
  }
  return s;
}

}  // namespace trigrasp::planning

// HandModelBuilder: fingers (links, spread and flex joints), closing signs, which finger is the
// thumb, the pads, and the dof roles.

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_geometry.h"
#include "kinematics/internal/hand_builder.h"

namespace trigrasp::kinematics::internal {

namespace {

// A spread joint turns the finger about an axis within this angle of the approach (30 degrees).
constexpr double kSpreadAxisCos = 0.8660254037844386;

}  // namespace

void HandModelBuilder::SetupFingerJoints() {
  // The palm pad first: its normal is the approach, which the derivations below need.
  PadSpec palm = desc_.palm.front();
  if (palm.link.empty()) palm.link = m_.root_link_name();
  const Pad palm_pad = ResolvePad(palm, -1);
  if (!m_.ancestor_joints(palm_pad.link).empty()) {
    Fail(palm.where + ".link", "the palm pad must sit on the root link or a link fixed to it");
  }
  HandData ref(m_);
  ForwardKinematics(m_, m_.q_reference_, &ref, FkLevel::kPoses);
  m_.approach_ = ref.X_HL[palm_pad.link].linear() * palm_pad.nhat_LP;

  for (size_t f = 0; f < desc_.fingers.size(); ++f) {
    const FingerSpec& spec = desc_.fingers[f];
    Finger finger;
    finger.name = spec.name;
    std::vector<int> movable;  // the finger's movable joints
    for (const std::string& name : spec.links) {
      const int l = m_.LinkIndex(name);
      if (l < 0) Fail(spec.where + ".links", "no link " + name);
      if (m_.links_[l].finger >= 0) Fail(spec.where + ".links", "link in two fingers: " + name);
      m_.links_[l].finger = static_cast<int>(f);
      finger.links.push_back(l);
      const int j = m_.links_[l].joint;
      if (j < 0) continue;
      movable.push_back(j);
      const int d = m_.joint_dof_[j];
      if (std::find(finger.dofs.begin(), finger.dofs.end(), d) == finger.dofs.end()) {
        finger.dofs.push_back(d);
      }
    }
    // Chain order: a joint's ancestors come first.
    std::sort(movable.begin(), movable.end(), [&](int a, int b) {
      return m_.ancestor_joints(m_.joint_link(a)).size() <
             m_.ancestor_joints(m_.joint_link(b)).size();
    });
    auto finger_joint = [&](const std::string& name, const std::string& where) {
      const int j = m_.JointIndex(name);
      if (j < 0) Fail(where, "no movable joint " + name);
      if (std::find(movable.begin(), movable.end(), j) == movable.end()) {
        Fail(where, "joint " + name + " does not move a link of this finger");
      }
      return j;
    };
    for (const std::string& name : spec.flex) {
      finger.flex_joints.push_back(finger_joint(name, spec.where + ".flex_joints"));
    }
    auto is_flex = [&](int j) {
      return std::find(finger.flex_joints.begin(), finger.flex_joints.end(), j) !=
             finger.flex_joints.end();
    };
    if (spec.spread) {
      finger.spread_joint = finger_joint(*spec.spread, spec.where + ".spread_joint");
      if (is_flex(finger.spread_joint)) {
        Fail(spec.where + ".spread_joint", "joint " + *spec.spread + " is also a flex joint");
      }
    } else if (!spec.spread_given) {
      // Derived: a revolute joint (not a named flex joint) turning about the approach.
      for (int j : movable) {
        const bool revolute = m_.link(m_.joint_link(j)).joint_type == JointType::kRevolute;
        if (is_flex(j) || !revolute || std::abs(ref.axis_H[j].dot(m_.approach_)) < kSpreadAxisCos) {
          continue;
        }
        if (finger.spread_joint >= 0) {
          Fail(spec.where + ".spread_joint",
               "joints " + m_.joint_names_[finger.spread_joint] + " and " + m_.joint_names_[j] +
                   " both turn about the approach: name the spread joint");
        }
        finger.spread_joint = j;
      }
    }
    if (finger.flex_joints.empty()) {
      for (int j : movable) {
        if (j != finger.spread_joint) finger.flex_joints.push_back(j);
      }
    }
    if (finger.flex_joints.empty())
      Fail(spec.where + ".flex_joints", "the finger has no flex joint");
    if (static_cast<int>(finger.flex_joints.size()) > kMaxFlexJoints) {
      Fail(spec.where + ".flex_joints",
           "more than " + std::to_string(kMaxFlexJoints) + " flex joints: name them");
    }
    if (finger.spread_joint >= 0 && m_.joint_multiplier_[finger.spread_joint] != 0) {
      finger.spread_dof = m_.joint_dof_[finger.spread_joint];
    }
    finger.proximal_dof = m_.joint_dof_[finger.flex_joints.front()];
    finger.distal_dof = m_.joint_dof_[finger.flex_joints.back()];
    m_.fingers_.push_back(std::move(finger));
  }
}

void HandModelBuilder::SetupClosingSigns() {
  HandData ref(m_);
  ForwardKinematics(m_, m_.q_reference_, &ref, FkLevel::kPoses);
  const Eigen::Vector3d& a = m_.approach_;
  // The hand's axis: through the finger bases' centroid, along the approach.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (size_t f = 0; f < m_.fingers_.size(); ++f) {
    center += FingerBase(m_, ref, static_cast<int>(f)) / m_.fingers_.size();
  }
  for (size_t f = 0; f < m_.fingers_.size(); ++f) {
    Finger& finger = m_.fingers_[f];
    const FingerSpec& spec = desc_.fingers[f];
    const int n = static_cast<int>(finger.flex_joints.size());
    if (!spec.closing.empty() && static_cast<int>(spec.closing.size()) != n) {
      Fail(spec.where + ".closing", "has " + std::to_string(spec.closing.size()) + " signs for " +
                                        std::to_string(n) + " flex joints");
    }
    // The fingertip: the finger's hull vertex farthest from its first flex joint.
    const Eigen::Vector3d base = FingerBase(m_, ref, static_cast<int>(f));
    Eigen::Vector3d tip = base;
    for (int l : finger.links) {
      const LinkHull& h = m_.links_[l].hull;
      for (int i = 0; i < h.vertices.cols(); ++i) {
        const Eigen::Vector3d v = ref.X_HL[l] * h.vertices.col(i);
        if ((v - base).norm() > (tip - base).norm()) tip = v;
      }
    }
    // Closing moves the tip towards the hand's axis and/or along the approach.
    Eigen::Vector3d inward = center + a * a.dot(tip - center) - tip;
    inward = inward.norm() > 1e-3 ? Eigen::Vector3d(inward.normalized()) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d w = inward + a;
    for (int k = 0; k < n; ++k) {
      const int j = finger.flex_joints[k];
      const bool revolute = m_.link(m_.joint_link(j)).joint_type == JointType::kRevolute;
      const Eigen::Vector3d v =
          revolute ? Eigen::Vector3d(ref.axis_H[j].cross(tip - ref.origin_H[j])) : ref.axis_H[j];
      const double s = v.dot(w);
      const bool clear = std::abs(s) > 1e-3 * v.norm() && v.norm() > 1e-9;
      const int derived = s > 0 ? 1 : -1;
      if (!spec.closing.empty()) {
        finger.closing_signs.push_back(spec.closing[k]);
      } else if (desc_.legacy) {
        // The older form's "closing" meant "the joint increases".
        finger.closing_signs.push_back(1);
        if (clear && derived < 0) {
          m_.warnings_.push_back("finger " + finger.name + ": increasing " + m_.joint_names_[j] +
                                 " opens the finger at the reference pose; give \"closing\" "
                                 "(this description assumes +1)");
        }
      } else {
        if (!clear) {
          Fail(spec.where + ".closing", "cannot tell from the geometry which way " +
                                            m_.joint_names_[j] + " closes: give \"closing\"");
        }
        finger.closing_signs.push_back(derived);
      }
    }
  }
}

void HandModelBuilder::SetupRoles() {
  const int nf = static_cast<int>(m_.fingers_.size());
  int thumb = -1;
  if (desc_.thumb) {
    thumb = m_.FingerIndex(*desc_.thumb);
    if (thumb < 0) Fail(desc_.path + ".thumb", "no finger named " + *desc_.thumb);
  } else if (desc_.legacy) {
    thumb = 2;  // the older form: F3 is the thumb
  } else {
    // The only finger without a spread joint, else the finger whose closing direction opposes
    // the other two most.
    int without = 0;
    for (int f = 0; f < nf; ++f) {
      if (m_.fingers_[f].spread_dof < 0) ++without, thumb = f;
    }
    if (without != 1) {
      HandData ref(m_);
      ForwardKinematics(m_, m_.q_reference_, &ref, FkLevel::kPoses);
      double best = 2;
      thumb = -1;
      for (int f = 0; f < nf; ++f) {
        const Eigen::Vector3d c = FingerClosingDirection(m_, ref, f);
        double score = 0;
        for (int g = 0; g < nf; ++g) {
          if (g != f) score += c.dot(FingerClosingDirection(m_, ref, g));
        }
        if (c.norm() > 0.5 && score < best - 1e-6) best = score, thumb = f;
      }
      if (thumb < 0 || best > -0.5) {
        Fail(desc_.path + ".thumb", "cannot tell which finger opposes the other two: name it");
      }
    }
  }
  m_.thumb_ = thumb;
  int k = 0;
  for (int f = 0; f < nf; ++f) {
    if (f != thumb) m_.pair_[k++] = f;
  }
}

void HandModelBuilder::SetupPads() {
  auto finger_pad = [&](int f, const std::optional<PadSpec>& given, bool tip) {
    const Finger& finger = m_.fingers_[f];
    PadSpec spec;
    if (given) {
      spec = *given;
    } else {
      spec.where = desc_.fingers[f].where + (tip ? ".tip_pad" : ".inner_pad");
      spec.closing = true;
    }
    if (spec.link.empty()) {
      spec.link =
          m_.link(m_.joint_link(tip ? finger.flex_joints.back() : finger.flex_joints.front())).name;
    }
    if (spec.name.empty()) spec.name = finger.name + (tip ? "_tip" : "_inner");
    return ResolvePad(spec, f);
  };
  m_.pads_.resize(kNumPads);
  for (int r = 0; r < 3; ++r) {
    const int f = m_.RoleFinger(r);
    m_.pads_[r] = finger_pad(f, desc_.fingers[f].tip_pad, true);
    m_.pads_[3 + r] = finger_pad(f, desc_.fingers[f].inner_pad, false);
  }
  PadSpec palm = desc_.palm.front();
  if (palm.link.empty()) palm.link = m_.root_link_name();
  if (palm.name.empty()) palm.name = "palm";
  m_.pads_[static_cast<int>(PadId::kPalm)] = ResolvePad(palm, -1);
  for (size_t f = 0; f < desc_.fingers.size(); ++f) {
    for (const PadSpec& spec : desc_.fingers[f].pads) {
      if (spec.link.empty()) Fail(spec.where + ".link", "missing");
      m_.pads_.push_back(ResolvePad(spec, static_cast<int>(f)));
    }
  }
  for (size_t k = 1; k < desc_.palm.size(); ++k) {
    PadSpec spec = desc_.palm[k];
    if (spec.link.empty()) spec.link = m_.root_link_name();
    const Pad pad = ResolvePad(spec, -1);
    if (!m_.ancestor_joints(pad.link).empty()) {
      Fail(spec.where + ".link", "palm pads must sit on the root link or a link fixed to it");
    }
    m_.pads_.push_back(pad);
  }
  for (size_t p = 0; p < m_.pads_.size(); ++p) {
    const Pad& pad = m_.pads_[p];
    for (size_t q = 0; q < p; ++q) {
      if (m_.pads_[q].name == pad.name) Fail(desc_.path, "two pads named " + pad.name);
    }
    if (pad.finger < 0) continue;
    Finger& finger = m_.fingers_[pad.finger];
    finger.pads.push_back(static_cast<int>(p));
    if (p < 3) finger.tip_pad = static_cast<int>(p);
    if (p >= 3 && p < 6) finger.inner_pad = static_cast<int>(p);
  }
}

void HandModelBuilder::SetupDofRoles() {
  const int nd = m_.num_dofs();
  m_.dof_closing_sign_.assign(nd, 0);
  m_.dof_is_spread_.assign(nd, 0);
  for (const Finger& f : m_.fingers_) {
    for (size_t k = 0; k < f.flex_joints.size(); ++k) {
      const int j = f.flex_joints[k];
      const double mult = m_.joint_multiplier_[j];
      int& sign = m_.dof_closing_sign_[m_.joint_dof_[j]];
      if (mult != 0 && sign == 0) sign = mult > 0 ? f.closing_signs[k] : -f.closing_signs[k];
    }
    if (f.spread_dof >= 0) m_.dof_is_spread_[f.spread_dof] = 1;
  }
}

}  // namespace trigrasp::kinematics::internal

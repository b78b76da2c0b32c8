#include "json/kinematics_json.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "json/output.h"

namespace trigrasp::json {

namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

nlohmann::json Vec(const Eigen::Vector3d& v) {
  return nlohmann::json::array({JsonNumber(v.x()), JsonNumber(v.y()), JsonNumber(v.z())});
}

}  // namespace

Eigen::VectorXd ParseHandJoints(const kinematics::HandModel& hand, const nlohmann::json& joints) {
  if (!joints.is_object()) {
    throw std::invalid_argument("joints: expected a JSON object {\"joint_name\": value, ...}");
  }
  const int nj = hand.num_joints(), nd = hand.num_dofs();
  std::vector<bool> given(nj, false);
  Eigen::VectorXd value = Eigen::VectorXd::Zero(nj);
  for (const auto& [name, v] : joints.items()) {
    const int j = hand.JointIndex(name);
    if (j < 0) {
      throw std::invalid_argument("joints: unknown joint \"" + name + "\" for hand " + hand.name());
    }
    if (!v.is_number()) {
      throw std::invalid_argument("joints: value of \"" + name + "\" is not a number");
    }
    value[j] = v.get<double>();
    if (!std::isfinite(value[j])) {
      throw std::invalid_argument("joints: value of \"" + name + "\" is not finite");
    }
    constexpr double kSlack = 1e-9;
    if (value[j] < hand.joint_lower()[j] - kSlack || value[j] > hand.joint_upper()[j] + kSlack) {
      throw std::invalid_argument("joints: " + name + " = " + Num(value[j]) +
                                  " is outside its limits [" + Num(hand.joint_lower()[j]) + ", " +
                                  Num(hand.joint_upper()[j]) + "]");
    }
    given[j] = true;
  }
  // Each dof from its own joint if given, else from the first given joint coupled to it (a joint
  // held at a constant, multiplier 0, sets no dof).
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nd);
  std::vector<int> source(nd, -1);
  for (int d = 0; d < nd; ++d) {
    const int j = hand.JointIndex(hand.dof_names()[d]);
    if (given[j]) q[d] = value[j], source[d] = j;
  }
  for (int j = 0; j < nj; ++j) {
    const int d = hand.joint_dof()[j];
    if (given[j] && source[d] < 0 && hand.joint_multiplier()[j] != 0) {
      q[d] = (value[j] - hand.coupling_offset()[j]) / hand.joint_multiplier()[j];
      source[d] = j;
    }
  }
  const Eigen::VectorXd implied = hand.JointValues(q);
  for (int j = 0; j < nj; ++j) {
    const int d = hand.joint_dof()[j];
    if (given[j] && hand.joint_multiplier()[j] == 0 && std::abs(implied[j] - value[j]) > 1e-9) {
      throw std::invalid_argument("joints: " + hand.joint_names()[j] + " = " + Num(value[j]) +
                                  " contradicts its coupling (held at " +
                                  Num(hand.coupling_offset()[j]) + ")");
    }
    if (given[j] && std::abs(implied[j] - value[j]) > 1e-9) {
      throw std::invalid_argument(
          "joints: " + hand.joint_names()[j] + " = " + Num(value[j]) + " contradicts " +
          hand.joint_names()[source[d]] + " = " + Num(value[source[d]]) +
          " (coupled: " + hand.joint_names()[j] + " = " + Num(hand.joint_multiplier()[j]) + " x " +
          hand.dof_names()[d] + " + " + Num(hand.coupling_offset()[j]) + ")");
    }
    if (source[d] >= 0 &&
        (implied[j] < hand.joint_lower()[j] - 1e-9 || implied[j] > hand.joint_upper()[j] + 1e-9)) {
      throw std::invalid_argument("joints: " + hand.joint_names()[source[d]] + " = " +
                                  Num(value[source[d]]) + " puts coupled joint " +
                                  hand.joint_names()[j] + " at " + Num(implied[j]) +
                                  ", outside its limits [" + Num(hand.joint_lower()[j]) + ", " +
                                  Num(hand.joint_upper()[j]) + "]");
    }
  }
  return q;
}

nlohmann::json HandJointsJson(const kinematics::HandModel& hand, const Eigen::VectorXd& q) {
  const Eigen::VectorXd v = hand.JointValues(q);
  nlohmann::json out = nlohmann::json::object();
  for (int j = 0; j < hand.num_joints(); ++j) out[hand.joint_names()[j]] = JsonNumber(v[j]);
  return out;
}

nlohmann::json HandPoseJson(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond quat(X.linear());
  quat.normalize();
  if (quat.w() < 0) quat.coeffs() *= -1;
  return {{"position", Vec(X.translation())},
          {"quaternion", nlohmann::json::array({JsonNumber(quat.w()), JsonNumber(quat.x()),
                                                JsonNumber(quat.y()), JsonNumber(quat.z())})}};
}

nlohmann::json HandFkJson(const kinematics::HandModel& hand, const kinematics::HandData& data) {
  nlohmann::json links = nlohmann::json::object();
  for (int i = 0; i < hand.num_links(); ++i) links[hand.link(i).name] = HandPoseJson(data.X_HL[i]);
  nlohmann::json pads = nlohmann::json::object();
  for (int p = 0; p < hand.num_pads(); ++p) {
    const auto id = static_cast<kinematics::PadId>(p);
    pads[hand.pad(p).name] = {{"finger", std::string(hand.PadFingerName(id))},
                              {"link", hand.pad(id).link_name},
                              {"position", Vec(data.pads[p].p_HP)},
                              {"normal", Vec(data.pads[p].nhat_HP)}};
  }
  Eigen::VectorXd q = data.q;
  return {{"hand", hand.name()},
          {"root_link", hand.root_link_name()},
          {"joints", HandJointsJson(hand, q)},
          {"links", links},
          {"pads", pads}};
}

}  // namespace trigrasp::json

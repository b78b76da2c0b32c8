#include "kinematics/hand_model.h"

#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "kinematics/internal/hand_builder.h"
#include "meshes/data_directory.h"

namespace trigrasp::kinematics {

namespace {

constexpr std::array<std::string_view, kNumPads> kPadNames = {
    "F1_tip", "F2_tip", "F3_tip", "F1_inner", "F2_inner", "F3_inner", "palm"};

}  // namespace

std::string_view PadName(PadId pad) { return kPadNames[static_cast<int>(pad)]; }

std::optional<PadId> PadFromName(std::string_view name) {
  for (int i = 0; i < kNumPads; ++i) {
    if (kPadNames[i] == name) return static_cast<PadId>(i);
  }
  return std::nullopt;
}

std::string_view PadFinger(PadId pad) {
  switch (PadFingerIndex(pad)) {
    case 0:
      return "F1";
    case 1:
      return "F2";
    case 2:
      return "F3";
    default:
      return "palm";
  }
}

int PadFingerIndex(PadId pad) {
  const int i = static_cast<int>(pad);
  return i < 6 ? i % 3 : -1;
}

HandModel HandModel::FromDescriptionFile(const std::string& path) {
  return internal::HandModelBuilder::Build(path);
}

int HandModel::JointIndex(std::string_view name) const {
  for (size_t j = 0; j < joint_names_.size(); ++j) {
    if (joint_names_[j] == name) return static_cast<int>(j);
  }
  return -1;
}

int HandModel::LinkIndex(std::string_view name) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int HandModel::PadIndex(std::string_view name) const {
  for (size_t i = 0; i < pads_.size(); ++i) {
    if (pads_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int HandModel::FingerIndex(std::string_view name) const {
  for (size_t i = 0; i < fingers_.size(); ++i) {
    if (fingers_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string_view HandModel::PadFingerName(PadId pad) const {
  const int f = pads_[static_cast<int>(pad)].finger;
  return f < 0 ? std::string_view("palm") : std::string_view(fingers_[f].name);
}

const Preshape& HandModel::preshape(std::string_view grasp_type) const {
  for (const Preshape& p : preshapes_) {
    if (p.grasp_type == grasp_type) return p;
  }
  throw std::invalid_argument("preshape: unknown grasp type \"" + std::string(grasp_type) + "\"");
}

Eigen::VectorXd HandModel::JointValues(const Eigen::VectorXd& q) const {
  if (q.size() != num_dofs()) {
    throw std::invalid_argument("JointValues: q has size " + std::to_string(q.size()) +
                                ", expected " + std::to_string(num_dofs()));
  }
  return coupling_ * q + coupling_offset_;
}

bool HandModel::DofsFromJointValues(const Eigen::VectorXd& joint_values, Eigen::VectorXd* q,
                                    std::string* error, double tolerance) const {
  if (joint_values.size() != num_joints()) {
    throw std::invalid_argument("DofsFromJointValues: joint_values has size " +
                                std::to_string(joint_values.size()) + ", expected " +
                                std::to_string(num_joints()));
  }
  Eigen::VectorXd out(num_dofs());
  for (int d = 0; d < num_dofs(); ++d) out[d] = joint_values[JointIndex(dof_names_[d])];
  const Eigen::VectorXd back = coupling_ * out + coupling_offset_;
  for (int j = 0; j < num_joints(); ++j) {
    if (std::abs(back[j] - joint_values[j]) > tolerance) {
      if (error) {
        std::ostringstream os;
        os << "joint " << joint_names_[j] << " = " << joint_values[j]
           << " contradicts its coupling to " << dof_names_[joint_dof_[j]] << " ("
           << joint_multiplier_[j] << " x " << dof_names_[joint_dof_[j]] << " + "
           << coupling_offset_[j] << " = " << back[j] << ")";
        *error = os.str();
      }
      return false;
    }
  }
  if (q) *q = out;
  return true;
}

bool HandModel::WithinLimits(const Eigen::VectorXd& q, double tol) const {
  if (q.size() != num_dofs()) return false;
  for (int d = 0; d < num_dofs(); ++d) {
    if (!(q[d] >= q_lower_[d] - tol && q[d] <= q_upper_[d] + tol)) return false;
  }
  return true;
}

std::vector<std::string> BundledHandNames() { return {"barrett8", "bh282", "bh280", "sdh", "kg3"}; }

HandModel LoadHand(const std::string& name_or_path) {
  const std::vector<std::string> names = BundledHandNames();
  for (const auto& name : names) {
    if (name == name_or_path) {
      return HandModel::FromDescriptionFile(meshes::DataDirectory() + "/kinematics/hands/" + name +
                                            ".json");
    }
  }
  if (!std::filesystem::exists(name_or_path)) {
    std::string list;
    for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
    throw std::invalid_argument("hand: " + name_or_path + " is neither a bundled hand (" + list +
                                ") nor a file");
  }
  return HandModel::FromDescriptionFile(name_or_path);
}

}  // namespace trigrasp::kinematics

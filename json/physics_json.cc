#include "json/physics_json.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include "json/output.h"

namespace trigrasp::json {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

[[noreturn]] void Bad(const std::string& what, const std::string& msg) {
  throw std::invalid_argument(what + ": " + msg);
}

const nlohmann::json& Field(const nlohmann::json& j, const char* key, const std::string& path,
                            const std::string& what) {
  if (!j.is_object() || !j.contains(key)) Bad(what, "missing field '" + path + "'");
  return j.at(key);
}

Eigen::VectorXd Numbers(const nlohmann::json& j, int n, const std::string& path,
                        const std::string& what) {
  if (!j.is_array() || static_cast<int>(j.size()) != n) {
    Bad(what, "'" + path + "' must be an array of " + std::to_string(n) + " numbers");
  }
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>())) {
      Bad(what, "'" + path + "' must be an array of " + std::to_string(n) + " finite numbers");
    }
    v(i) = j[i].get<double>();
  }
  return v;
}

}  // namespace

PlanForValidation ParsePlanForValidation(const nlohmann::json& plan, const std::string& what) {
  PlanForValidation out;
  if (!plan.is_object()) Bad(what, "a plan must be a JSON object");
  if (plan.contains("status") && plan["status"].is_string()) out.status = plan["status"];
  const nlohmann::json& object = Field(plan, "object", "object", what);
  const nlohmann::json& source = Field(object, "source", "object.source", what);
  if (!source.is_string() || source.get<std::string>().empty()) {
    Bad(what, "'object.source' must be a non-empty string");
  }
  out.object_source = source;
  const nlohmann::json& hand = Field(plan, "hand", "hand", what);
  if (!hand.is_string() || hand.get<std::string>().empty()) {
    Bad(what, "'hand' must be a non-empty string");
  }
  out.hand = hand;
  if (!plan.contains("grasp") || plan["grasp"].is_null()) {
    Bad(what, "the plan has no grasp (status '" + out.status + "')");
  }
  const nlohmann::json& grasp = plan["grasp"];
  const nlohmann::json& pose = Field(grasp, "wrist_pose", "grasp.wrist_pose", what);
  const Eigen::VectorXd p = Numbers(Field(pose, "position", "grasp.wrist_pose.position", what), 3,
                                    "grasp.wrist_pose.position", what);
  const Eigen::VectorXd q = Numbers(Field(pose, "quaternion", "grasp.wrist_pose.quaternion", what),
                                    4, "grasp.wrist_pose.quaternion", what);
  if (std::abs(q.norm() - 1.0) > 1e-6) {
    Bad(what, "'grasp.wrist_pose.quaternion' must have unit norm (within 1e-6), it has " +
                  std::to_string(q.norm()));
  }
  out.X_OH = Eigen::Isometry3d::Identity();
  out.X_OH.translation() = p;
  out.X_OH.linear() = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
  const nlohmann::json& joints = Field(grasp, "joints", "grasp.joints", what);
  if (!joints.is_object()) Bad(what, "'grasp.joints' must be an object {name: value}");
  for (auto it = joints.begin(); it != joints.end(); ++it) {
    if (!it.value().is_number() || !std::isfinite(it.value().get<double>())) {
      Bad(what, "'grasp.joints." + it.key() + "' must be a finite number");
    }
    out.joints.emplace_back(it.key(), it.value().get<double>());
  }
  return out;
}

Eigen::VectorXd JointVectorFromNames(const kinematics::HandModel& hand,
                                     const std::vector<std::pair<std::string, double>>& joints,
                                     const std::string& what) {
  Eigen::VectorXd values(hand.num_joints());
  std::vector<char> seen(hand.num_joints(), 0);
  for (const auto& [name, value] : joints) {
    const int j = hand.JointIndex(name);
    if (j < 0) Bad(what, "'grasp.joints' names '" + name + "', not a joint of hand " + hand.name());
    if (seen[j]) Bad(what, "'grasp.joints' gives '" + name + "' twice");
    seen[j] = 1;
    values(j) = value;
  }
  for (int j = 0; j < hand.num_joints(); ++j) {
    if (!seen[j]) Bad(what, "'grasp.joints' lacks joint '" + hand.joint_names()[j] + "'");
  }
  return values;
}

nlohmann::json ValidationResultToJson(const physics::ValidationResult& result) {
  nlohmann::json j;
  j["held"] = result.held;
  j["failed_phase"] = result.held ? nlohmann::json(nullptr)
                                  : nlohmann::json(std::string(PhaseName(result.failed_phase)));
  j["initial_penetration_m"] = JsonNumber(result.initial_penetration_m);
  j["initial_contacts"] = result.initial_contacts;
  nlohmann::json phases = nlohmann::json::array();
  for (const physics::PhaseResult& p : result.phases) {
    phases.push_back({{"phase", std::string(PhaseName(p.phase))},
                      {"held", p.held},
                      {"max_displacement_m", JsonNumber(p.max_displacement_m)},
                      {"max_rotation_deg", JsonNumber(p.max_rotation_rad * kRadToDeg)},
                      {"final_displacement_m", JsonNumber(p.final_displacement_m)},
                      {"final_contacts", p.final_contacts}});
  }
  j["phases"] = phases;
  j["simulated_time_s"] = JsonNumber(result.simulated_time_s);
  j["warnings"] = result.warnings;
  return j;
}

nlohmann::json ValidationOptionsToJson(const physics::ValidationOptions& o) {
  return {{"object_mass_kg", o.object_mass},
          {"sliding_friction", o.sliding_friction},
          {"torsional_friction_m", o.torsional_friction},
          {"timestep_s", o.timestep},
          {"impratio", o.impratio},
          {"kp_Nm_per_rad", o.kp},
          {"joint_damping", o.joint_damping},
          {"link_mass_kg", o.link_mass},
          {"squeeze_rad", o.squeeze},
          {"close_time_s", o.close_time},
          {"settle_time_s", o.settle_time},
          {"push_time_s", o.push_time},
          {"push_force_N", o.object_mass * o.push_acceleration},
          {"gravity", o.gravity},
          {"max_displacement_m", o.max_displacement},
          {"max_rotation_deg", o.max_rotation * kRadToDeg},
          {"max_initial_penetration_m", o.max_initial_penetration},
          {"rest_stop", o.rest_stop},
          {"rest_speed_m_per_s", o.rest_speed},
          {"rest_angular_speed_rad_per_s", o.rest_angular_speed},
          {"rest_window_s", o.rest_window}};
}

nlohmann::json PhysicsObjectToJson(const physics::PhysicsObject& object) {
  return {{"source", object.source},
          {"collision", object.collision_source},
          {"shapes", object.shapes.size()},
          {"inertia", object.inertia_source},
          {"com", {object.com_O.x(), object.com_O.y(), object.com_O.z()}}};
}

}  // namespace trigrasp::json

#include "json/dataset_json.h"

#include <variant>

#include "json/output.h"

namespace trigrasp::json {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) {
  return {JsonNumber(v.x()), JsonNumber(v.y()), JsonNumber(v.z())};
}

json Attrs(const dataset::Attributes& attrs) {
  json j = json::object();
  for (const auto& [name, value] : attrs) {
    j[name] = std::visit([](const auto& x) { return json(x); }, value);
  }
  return j;
}

json GraspToJson(const dataset::GraspRecord& g, const std::vector<std::string>& joint_names) {
  json preform = json::object();
  for (const auto& [name, value] : g.preform) preform[name] = JsonNumber(value);
  json joints = json::object();
  for (size_t k = 0; k < joint_names.size(); ++k) {
    joints[joint_names[k]] = g.joints[static_cast<Eigen::Index>(k)];
  }
  json contacts = json::array();
  for (const dataset::ContactRecord& c : g.contacts) {
    contacts.push_back({{"finger", c.finger},
                        {"link", c.link},
                        {"point", Vec(c.p_OC)},
                        {"normal", Vec(c.nhat_OC)}});
  }
  const Eigen::Vector4d& q = g.quaternion_wxyz;
  json out = {{"type", g.type},
              {"preform", preform},
              {"wrist_pose", {{"position", Vec(g.p_OH)}, {"quaternion", {q[0], q[1], q[2], q[3]}}}},
              {"joints", joints},
              {"contacts", contacts},
              {"quality",
               {{"force_closure", g.force_closure},
                {"J", JsonNumber(g.J)},
                {"J_normalized", g.J_normalized},
                {"epsilon", g.epsilon},
                {"volume", g.volume}}},
              {"max_penetration_m", g.max_penetration_m},
              {"max_reach_error_m", g.max_reach_error_m}};
  if (g.physics) {
    out["physics"] = {
        {"held", g.physics->held},
        {"failed_phase", g.physics->held ? json(nullptr) : json(g.physics->failed_phase)},
        {"max_push_held_g", g.physics->max_push_held_g}};
  }
  return out;
}

}  // namespace

nlohmann::json GraspFileToJson(const dataset::GraspFile& file) {
  json grasps = json::array();
  for (const dataset::GraspRecord& g : file.grasps)
    grasps.push_back(GraspToJson(g, file.joint_names));
  return {{"status", file.status},
          {"message", file.message},
          {"object",
           {{"source", file.object_source},
            {"scale", file.object_scale},
            {"center", Vec(file.object_center)},
            {"torque_scale", file.object_torque_scale}}},
          {"hand", file.hand},
          {"planner", file.planner},
          {"settings", Attrs(file.settings)},
          {"grasp", grasps.empty() ? json(nullptr) : grasps.front()},
          {"grasps", grasps},
          {"stats", Attrs(file.stats)}};
}

}  // namespace trigrasp::json

#include "json/plan_json.h"

#include <Eigen/Geometry>
#include <cmath>

#include "json/hand_record.h"
#include "json/meshes_json.h"
#include "json/output.h"
#include "json/quality_json.h"
#include "opt/nlopt_backend.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::json {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) {
  return nlohmann::json::array({JsonNumber(v.x()), JsonNumber(v.y()), JsonNumber(v.z())});
}

}  // namespace

nlohmann::json PoseToJson(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return {{"position", Vec(X.translation())},
          {"quaternion", nlohmann::json::array({q.w(), q.x(), q.y(), q.z()})}};
}

nlohmann::json PlanPrimitiveToJson(const meshes::Primitive& primitive, double fit_score) {
  nlohmann::json j = PrimitiveToJson(primitive);
  j["fit_score"] = JsonNumber(fit_score);
  return j;
}

nlohmann::json PlannedGraspToJson(const planning::PlannedGrasp& grasp,
                                  const kinematics::HandModel& hand) {
  nlohmann::json preform = nlohmann::json::object();
  for (const auto& [name, value] : grasp.preform) preform[name] = JsonNumber(value);
  nlohmann::json joints = nlohmann::json::object();
  const Eigen::VectorXd values = hand.JointValues(grasp.q);
  for (int j = 0; j < hand.num_joints(); ++j) joints[hand.joint_names()[j]] = values[j];
  nlohmann::json contacts = nlohmann::json::array();
  for (const planning::GraspContact& c : grasp.contacts) {
    contacts.push_back({{"finger", c.finger},
                        {"link", c.link},
                        {"point", Vec(c.p_OC)},
                        {"normal", Vec(c.nhat_OC)}});
  }
  return {{"type", std::string(taxonomy::GraspTypeName(grasp.type))},
          {"preform", preform},
          {"wrist_pose", PoseToJson(grasp.X_OH)},
          {"joints", joints},
          {"contacts", contacts},
          {"quality", QualityToJson(grasp.quality)},
          {"max_penetration_m", JsonNumber(grasp.max_penetration_m)},
          {"max_reach_error_m", JsonNumber(grasp.max_reach_error_m)},
          {"max_self_penetration_m", JsonNumber(grasp.max_self_penetration_m)}};
}

nlohmann::json PlanSettingsToJson(const planning::PlanRequest& request,
                                  const planning::PlannerOptions& options) {
  const planning::Budget& budget = request.budget;
  nlohmann::json settings = {
      {"friction", request.quality.friction},
      {"cone_edges", request.quality.cone_edges},
      {"seed", request.seed},
      {"time_limit_ms",
       budget.time_limit_ms > 0 ? nlohmann::json(budget.time_limit_ms) : nlohmann::json(nullptr)},
      {"max_evaluations", budget.max_evaluations > 0 ? nlohmann::json(budget.max_evaluations)
                                                     : nlohmann::json(nullptr)},
      {"table", request.acceptance.table},
      {"grasp_types", nlohmann::json::array()}};
  for (taxonomy::GraspType t : request.GraspTypesToTry()) {
    settings["grasp_types"].push_back(std::string(taxonomy::GraspTypeName(t)));
  }
  if (request.acceptance.table) settings["z_table"] = request.acceptance.z_table;
  switch (options.planner) {
    case planning::PlannerKind::kRandom:
      settings["trials_per_type"] = options.random.trials_per_type;
      settings["max_rounds"] = options.random.max_rounds;
      settings["perturbation"] = options.random.perturbation;
      settings["j_threshold"] = options.random.j_threshold;
      break;
    case planning::PlannerKind::kOptimize:
      settings["stages"] = planning::StagesName(options.optimize.stages);
      settings["nlopt_algorithm"] =
          std::string(opt::NloptAlgorithmName(options.optimize.nlopt_algorithm));
      break;
  }
  return settings;
}

nlohmann::json PlanToJson(const planning::PlanRequest& request,
                          const planning::PlannerOptions& options,
                          const planning::PlanResult& result, const std::string& hand_source,
                          bool grasp_set) {
  grasp_set = grasp_set || request.num_grasps > 1;
  const meshes::ObjectModel& object = *request.object;
  nlohmann::json j;
  j["status"] = std::string(planning::PlanStatusName(result.status));
  j["message"] = result.message;
  j["object"] = {{"source", object.source()},
                 {"center", Vec(object.center())},
                 {"torque_scale", JsonNumber(object.torque_scale())},
                 {"primitive", PlanPrimitiveToJson(request.virtual_primitive, request.fit_score)}};
  j["hand"] = PlanHandName(hand_source, *request.hand);
  j["hand_files"] = HandFilesJson(*request.hand);
  j["planner"] = std::string(planning::PlannerKindName(options.planner));
  j["settings"] = PlanSettingsToJson(request, options);
  j["grasp"] =
      result.grasp ? PlannedGraspToJson(*result.grasp, *request.hand) : nlohmann::json(nullptr);
  if (grasp_set) {
    j["settings"]["num_grasps"] = request.num_grasps;
    j["settings"]["diversity_min_position_m"] = request.diversity.min_position_m;
    j["settings"]["diversity_min_angle_deg"] = request.diversity.min_angle_rad * 180.0 / M_PI;
    j["grasps"] = nlohmann::json::array();
    for (const planning::PlannedGrasp& g : result.grasps) {
      j["grasps"].push_back(PlannedGraspToJson(g, *request.hand));
    }
  }
  // time_ms is the whole query, the time limit's scope: load + fit + plan.
  const planning::PlanStats& st = result.stats;
  j["stats"] = {{"time_ms", JsonNumber(st.load_ms + st.fit_ms + st.time_ms)},
                {"load_ms", JsonNumber(st.load_ms)},
                {"fit_ms", JsonNumber(st.fit_ms)},
                {"plan_ms", JsonNumber(st.time_ms)},
                {"quality_evaluations", result.stats.quality_evaluations},
                {"solver_iterations", result.stats.solver_iterations},
                {"seeds_tried", result.stats.seeds_tried}};
  return j;
}

}  // namespace trigrasp::json

// Writes a dataset file of real planned grasps for the h5py test, and beside it the same grasps
// in the contract JSON (the plan command's writer), which the test compares field by field:
//   write_sample_file OUT.h5 OUT.json
// The object is a cylinder (all four grasp types allowed), the hand bh282 (mimic joints); one
// random-planner grasp per grasp type, each replayed in physics (the 1 g protocol: held means
// 1 g held in every direction, else 0).

#include <cstdio>
#include <exception>
#include <string>

#include "dataset/grasp_file.h"
#include "dataset/grasp_record.h"
#include "dataset/versions.h"
#include "json/output.h"
#include "json/physics_json.h"
#include "json/plan_json.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "physics/grasp_validation.h"
#include "physics/physics_object.h"
#include "planning/plan_request.h"
#include "planning/random_planner.h"

int main(int argc, char** argv) {
  using namespace trigrasp;
  if (argc != 3) {
    std::fprintf(stderr, "usage: write_sample_file OUT.h5 OUT.json\n");
    return 2;
  }
  try {
    const std::string source = "cylinder:0.03,0.12";
    const meshes::ObjectModel object = meshes::LoadObject(source);
    const kinematics::HandModel hand = kinematics::LoadHand("bh282");
    const physics::PhysicsObject body = physics::MakePhysicsObject(object);
    const planning::PlanRequest request = planning::MakePlanRequest(object, hand);

    dataset::GraspFile file;
    file.object_source = source;
    file.object_name = "cylinder";
    file.object_center = object.center();
    file.object_torque_scale = object.torque_scale();
    file.hand = "bh282";
    file.planner = "random";
    file.seed = 1;
    file.status = "success";
    file.message = "one grasp per grasp type";
    file.settings = {{"friction", 0.5}, {"cone_edges", std::int64_t{8}}, {"validate", true}};
    file.versions = dataset::BuildVersions();
    file.joint_names = hand.joint_names();
    nlohmann::json doc = {
        {"grasps", nlohmann::json::array()},
        {"physics", nlohmann::json::array()},
        {"joint_names", hand.joint_names()},
        {"center", {object.center().x(), object.center().y(), object.center().z()}},
        {"torque_scale", object.torque_scale()}};
    for (taxonomy::GraspType type : request.GraspTypesToTry()) {
      planning::PlanRequest one_type = request;
      one_type.grasp_types = {type};
      const planning::PlanResult plan = planning::PlanRandom(one_type);
      if (plan.status != planning::PlanStatus::kSuccess) continue;
      const planning::PlannedGrasp& g = *plan.grasp;
      const physics::ValidationResult v =
          physics::ValidateGrasp(hand, body, g.X_OH, hand.JointValues(g.q));
      dataset::GraspRecord r = dataset::MakeGraspRecord(g, hand);
      r.physics = dataset::PhysicsRecord{
          v.held, v.held ? "" : std::string(physics::PhaseName(v.failed_phase)),
          v.held ? 1.0 : 0.0};
      file.grasps.push_back(r);
      doc["grasps"].push_back(json::PlannedGraspToJson(g, hand));
      doc["physics"].push_back(json::ValidationResultToJson(v));
    }
    if (file.grasps.size() < 2) {
      std::fprintf(stderr, "write_sample_file: only %zu grasp types planned\n", file.grasps.size());
      return 1;
    }
    dataset::WriteGraspFile(argv[1], file);
    json::WriteFileAtomically(argv[2], json::Dump(doc));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write_sample_file: %s\n", e.what());
    return 1;
  }
  return 0;
}

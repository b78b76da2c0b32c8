// `trigrasp validate PLAN.json`: replays a planned grasp in MuJoCo (contract §7, last paragraph).
// Exit 0 held, 1 dropped (the JSON names the failing phase), 2 bad input.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "json/hand_record.h"
#include "json/output.h"
#include "json/physics_json.h"
#include "kinematics/hand_model.h"
#include "meshes/primitives.h"
#include "physics/grasp_validation.h"
#include "physics/physics_object.h"

namespace trigrasp::cli {
namespace {

struct ValidateArgs {
  std::string plan_path;
  CommonArgs common;
  physics::ValidationOptions options;
};

// A relative mesh path in a plan is taken relative to the working directory, or else to the
// plan's folder; specs (box:..., cup, bundled names) pass through unchanged.
std::string ResolveSource(const std::string& source, const std::string& plan_path) {
  namespace fs = std::filesystem;
  if (meshes::LooksLikePrimitiveSpec(source) || fs::exists(source) || plan_path == "-") {
    return source;
  }
  const fs::path beside = fs::path(plan_path).parent_path() / source;
  if (fs::path(source).is_relative() && fs::exists(beside)) return beside.string();
  return source;
}

void RunValidate(const ValidateArgs& args, ExitCode* code) {
  if (!physics::MujocoAvailable()) {
    throw UsageError(
        "validate: this trigrasp was built without MuJoCo (install libmujoco-dev and reconfigure)");
  }
  const std::string& what = args.plan_path == "-" ? std::string("<stdin>") : args.plan_path;
  std::string error;
  if (!args.options.IsValid(&error)) throw UsageError(error);
  nlohmann::json plan;
  try {
    plan = nlohmann::json::parse(ReadTextFile(args.plan_path));
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(what + ": not valid JSON (" + e.what() + ")");
  }
  json::PlanForValidation parsed;
  const std::string plan_dir =
      args.plan_path == "-" ? "" : std::filesystem::path(args.plan_path).parent_path().string();
  try {
    parsed = json::ParsePlanForValidation(plan, what);  // its messages name the plan
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  kinematics::HandModel hand = [&] {
    try {
      return json::LoadPlanHand(plan, plan_dir);
    } catch (const std::invalid_argument& e) {
      throw UsageError(what + ": " + e.what());
    }
  }();
  Eigen::VectorXd joints;
  physics::PhysicsObject object;
  try {
    joints = json::JointVectorFromNames(hand, parsed.joints, what);
    object = physics::LoadPhysicsObject(ResolveSource(parsed.object_source, args.plan_path));
  } catch (const std::invalid_argument& e) {
    throw UsageError(what + ": " + e.what());
  }
  physics::ValidationResult result;
  try {
    result = physics::ValidateGrasp(hand, object, parsed.X_OH, joints, args.options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(what + ": " + e.what());
  }
  nlohmann::json out = json::ValidationResultToJson(result);
  out["plan"] = args.plan_path;
  out["hand"] = parsed.hand;
  out["object"] = json::PhysicsObjectToJson(object);
  out["settings"] = json::ValidationOptionsToJson(args.options);
  WriteOutput(args.common.out, json::Dump(out));
  code->value = result.held ? 0 : 1;
}

}  // namespace

void AddValidateCommand(CLI::App& app, ExitCode* code) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Replay a planned grasp in MuJoCo: hand fixed at the wrist pose, fingers squeezed, object "
      "free (100 g), 1 g pushes along +-x, +-y, +-z for 2 s each. Exit 0 held, 1 dropped.");
  cmd->add_option("plan", args->plan_path, "Plan JSON written by `trigrasp plan` (- = stdin)")
      ->required();
  cmd->add_option("--friction", args->options.sliding_friction, "Sliding friction (0.6)");
  cmd->add_option("--torsional-friction", args->options.torsional_friction,
                  "Torsional friction, metres (0.02)");
  cmd->add_option("--mass", args->options.object_mass, "Object mass, kg (0.1)");
  cmd->add_option("--squeeze", args->options.squeeze,
                  "Extra flexion beyond the planned joints, rad (0.1)");
  cmd->add_option("--push-time", args->options.push_time, "Seconds per push direction (2)");
  cmd->add_flag("--gravity", args->options.gravity,
                "Gravity -z (object frame) on during every stage (default off: the pushes are "
                "the load)");
  cmd->add_flag("--rest-stop", args->options.rest_stop,
                "End a push stage once the grasp is at rest (see README)");
  AddCommonOptions(cmd, &args->common,
                   "Prints {\"held\": true|false, \"failed_phase\": null|name, \"phases\": "
                   "[...]}.\nExit codes: 0 held, 1 dropped, 2 bad input (one line on stderr).",
                   "  trigrasp plan sphere:0.045 --out plan.json && trigrasp validate plan.json\n");
  cmd->callback([args, code] {
    Progress(args->common.quiet, "replaying " + args->plan_path + " in MuJoCo (7 phases)...");
    RunValidate(*args, code);
    Progress(args->common.quiet, code->value == 0 ? "held" : "dropped");
  });
}

}  // namespace trigrasp::cli

// `trigrasp plan OBJECT [options]`: the best grasp of an object (contract §7).
//
// A thin adapter: options -> planning::MakePlanRequest + planning::PlannerOptions ->
// planning::Plan -> json::PlanToJson -> stdout or --out, and the viewer page for --html.
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.h"
#include "cli/common.h"
#include "json/output.h"
#include "json/plan_json.h"
#include "json/viewer_page.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/optimizer.h"
#include "planning/plan_request.h"
#include "planning/planner.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kPlanFooter =
    R"(Grasp types (paper Table 2): box: pinch, thumb_supported_pinch; sphere: spherical,
palm_supported_pinch; cylinder: all four; cone: spherical, palm_supported_pinch.
--grasp-type takes one name or a comma-separated list (tried in that order).
Output (contract §7): {"status", "message", "object", "hand", "planner", "settings",
"grasp": {"type", "preform", "wrist_pose", "joints", "contacts", "quality",
"max_penetration_m", "max_reach_error_m", "max_self_penetration_m"} or null, "stats"}; with
--num-grasps K also "grasps": [up to K such grasps, best first, pairwise diverse: another grasp type, or the wrist
>= 1 cm or >= 15 deg from every kept grasp of its type] and "grasp" = grasps[0].
Exit codes: 0 grasp found, 1 no acceptable grasp (JSON still written, "message" says why),
2 bad input.)";

constexpr const char* kPlanExample =
    R"(  trigrasp plan 005_tomato_soup_can --out grasp.json --html grasp.html
  trigrasp plan box:0.06,0.04,0.2 --planner random --seed 3 --grasp-type pinch
  trigrasp plan 013_apple --planner random --num-grasps 16 --out apple_set.json
)";

struct PlanArgs {
  CommonArgs common;
  std::string object;
  std::string hand = "barrett8";
  std::string planner = "optimize";
  std::string grasp_types;
  double friction = 0.5;
  int cone_edges = 8;
  double time_limit_ms = 0;
  long max_evaluations = 0;
  std::uint64_t seed = 1;
  int num_grasps = 1;
  bool num_grasps_given = false;  // then the JSON has the "grasps" array, also for K = 1
  bool table = false;
  std::string html;
  // Random planner (paper Steps 1-6).
  int trials = 20;
  int rounds = 10;
  double perturbation = 0.05;
  double j_threshold = 0.1;
  // Optimiser.
  std::string stages = "nlopt,ipopt";
};

// The CLI's name for a request field or planner a library message starts with ("friction: ..."
// -> "--friction: ..."); other messages pass through.
std::string WithFlagNames(const std::string& message) {
  static const std::pair<const char*, const char*> kFlags[] = {
      {"planner: ", "--planner: "},
      {"random planner: ", "plan --planner random: "},
      {"optimizer: ", "plan --planner optimize: "},
      {"grasp_types: ", "--grasp-type: "},
      {"friction: ", "--friction: "},
      {"cone_edges: ", "--cone-edges: "},
      {"time_limit_ms: ", "--time-limit-ms: "},
      {"max_evaluations: ", "--max-evaluations: "},
      {"num_grasps: ", "--num-grasps: "}};
  for (const auto& [field, flag] : kFlags) {
    if (message.rfind(field, 0) == 0) return flag + message.substr(std::strlen(field));
  }
  return message;
}

void RunPlan(const PlanArgs& a, ExitCode* code) {
  planning::PlannerOptions options;
  options.planner = planning::PlannerKindFromName(a.planner);
  options.random.trials_per_type = a.trials;
  options.random.max_rounds = a.rounds;
  options.random.perturbation = a.perturbation;
  options.random.j_threshold = a.j_threshold;
  try {
    options.optimize.stages = planning::ParseStages(a.stages);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--") + e.what());
  }
  std::vector<taxonomy::GraspType> types;
  try {
    types = taxonomy::ParseGraspTypeList(a.grasp_types);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--grasp-type: ") + e.what());
  }

  // The time limit covers the whole query: loading and fitting count against it.
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  auto ms_since = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  const meshes::ObjectModel object = meshes::LoadObject(a.object);
  // The object's ray caster and distance field are built now and count as loading: the planner's
  // share of a time limit then holds only work that checks the clock.
  object.ray_caster();
  object.distance_field();
  const kinematics::HandModel hand = kinematics::LoadHand(a.hand);
  const double load_ms = ms_since(start);
  planning::PlanRequest request = planning::MakePlanRequest(object, hand, types);
  const double fit_ms = ms_since(start) - load_ms;
  request.quality.friction = a.friction;
  request.quality.cone_edges = a.cone_edges;
  request.acceptance.table = a.table;
  request.budget.time_limit_ms = a.time_limit_ms;
  request.budget.max_evaluations = a.max_evaluations;
  request.seed = a.seed;
  request.num_grasps = a.num_grasps;
  request.budget.spent_ms = load_ms + fit_ms;

  planning::PlanResult result = planning::Plan(request, options);
  result.stats.load_ms = load_ms;
  result.stats.fit_ms = fit_ms;
  const nlohmann::json plan =
      json::PlanToJson(request, options, result, a.hand, /*grasp_set=*/a.num_grasps_given);
  WriteOutput(a.common.out, json::Dump(plan));
  if (!a.html.empty()) WriteOutput(a.html, json::GraspPageHtml(plan, object, &hand));
  code->value = result.status == planning::PlanStatus::kSuccess ? 0 : 1;
}

}  // namespace

void AddPlanCommand(CLI::App& app, ExitCode* code) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan the best grasp of an object (contract §7)");
  cmd->add_option("OBJECT", a->object, "Mesh file (OBJ, STL, PLY) or primitive spec")->required();
  cmd->add_option("--hand", a->hand, "Hand: barrett8, bh282, bh280, sdh, kg3 or a description JSON")
      ->capture_default_str();
  cmd->add_option("--planner", a->planner, "optimize or random")->capture_default_str();
  cmd->add_option("--grasp-type", a->grasp_types,
                  "pinch|thumb_supported_pinch|spherical|palm_supported_pinch (or a comma list); "
                  "default: all Table 2 allows for the object's primitive");
  cmd->add_option("--friction", a->friction, "Friction coefficient mu")->capture_default_str();
  cmd->add_option("--cone-edges", a->cone_edges, "Friction cone edges m")->capture_default_str();
  cmd->add_option("--time-limit-ms", a->time_limit_ms,
                  "Wall-time budget of the whole query (loading, fitting, planning) [ms], 0 = none")
      ->capture_default_str();
  cmd->add_option("--max-evaluations", a->max_evaluations,
                  "Budget of quality evaluations, 0 = none")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Random seed (same seed, same answer)")->capture_default_str();
  CLI::Option* num_grasps = cmd->add_option(
      "--num-grasps", a->num_grasps,
      "K: the K best accepted grasps, diverse (\"grasps\" in the JSON, best first)");
  cmd->add_flag("--table", a->table,
                "The object rests on the plane z = min z of the mesh; the hand stays above it");
  cmd->add_option("--html", a->html, "Also write a self-contained viewer page here");
  cmd->add_option("--stages", a->stages,
                  "optimize: local improvers after the sampler, a comma list of nlopt (BOBYQA "
                  "over the preform) and ipopt (the NLP over preform, wrist and joints), or none")
      ->capture_default_str();
  cmd->add_option("--trials", a->trials, "random: N, evaluations per grasp type and round")
      ->capture_default_str();
  cmd->add_option("--rounds", a->rounds, "random: passes over the grasp types")
      ->capture_default_str();
  cmd->add_option("--perturbation", a->perturbation,
                  "random: perturbation std. dev., fraction of each parameter's range")
      ->capture_default_str();
  cmd->add_option("--j-threshold", a->j_threshold, "random: J below this is too marginal")
      ->capture_default_str();
  AddCommonOptions(cmd, &a->common, kPlanFooter, kPlanExample);
  cmd->callback([a, code, num_grasps]() {
    a->num_grasps_given = num_grasps->count() > 0;
    try {
      Progress(a->common.quiet,
               "planning " + a->object + " with " + a->hand + " (" + a->planner + " planner)...");
      RunPlan(*a, code);
      Progress(a->common.quiet, std::string("plan ") + (code->value == 0 ? "found" : "not found") +
                                    (a->common.out.empty() ? "" : ", wrote " + a->common.out));
    } catch (const std::invalid_argument& e) {
      throw UsageError(WithFlagNames(e.what()));
    }
  });
}

}  // namespace trigrasp::cli

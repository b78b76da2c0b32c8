// `trigrasp plan OBJECT [options]`: the best grasp of an object (contract §7).
//
// Structure: parse options -> PlanRequest (object, virtual primitive, hand, common settings) ->
// the planner switch (RunPlanner: "random" = planning::PlanRandom, "optimize" = opt/) ->
// contract §7 JSON (cli/plan_json.h) -> optional viewer page.
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/common.h"
#include "json/output.h"
#include "json/plan_json.h"
#include "json/viewer_page.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "meshes/primitive_fit.h"
#include "planning/acceptance.h"
#include "planning/optimizer.h"
#include "planning/random_planner.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kPlanFooter =
    R"(Grasp types (paper Table 2): box: pinch, thumb_supported_pinch; sphere: spherical,
palm_supported_pinch; cylinder: all four; cone: spherical, palm_supported_pinch.
--grasp-type takes one name or a comma-separated list (tried in that order).
Output (contract §7): {"status", "message", "object", "hand", "planner", "settings",
"grasp": {"type", "preform", "wrist_pose", "joints", "contacts", "quality",
"max_penetration_m", "max_reach_error_m"} or null, "stats"}.
Exit codes: 0 grasp found, 1 no acceptable grasp (JSON still written, "message" says why),
2 bad input.
Examples:
  trigrasp plan meshes/data/ycb/005_tomato_soup_can.obj --out grasp.json --html grasp.html
  trigrasp plan box:0.06,0.04,0.2 --planner random --seed 3 --grasp-type pinch)";

struct PlanArgs {
  bool quiet = false;
  std::string object;
  std::string hand = "barrett8";
  std::string planner = "optimize";
  std::string grasp_types;
  double friction = 0.5;
  int cone_edges = 8;
  double time_limit_ms = 0;
  long max_evaluations = 0;
  std::uint64_t seed = 1;
  bool table = false;
  std::string out;
  std::string html;
  // Random planner (paper Steps 1-6).
  int trials = 20;
  int rounds = 10;
  double perturbation = 0.05;
  double j_threshold = 0.1;
};

// Everything a planner needs, already validated.
struct PlanRequest {
  const meshes::ObjectModel* object = nullptr;
  meshes::Primitive primitive;  // virtual primitive (Step 1)
  double fit_score = 1.0;
  const kinematics::HandModel* hand = nullptr;
  std::vector<taxonomy::GraspType> grasp_types;  // empty: Table 2 for the primitive
  quality::QualityOptions quality;
  double time_limit_ms = 0;
  long max_evaluations = 0;
  std::uint64_t seed = 1;
  bool table = false;
  double z_table = 0;
  const PlanArgs* args = nullptr;  // planner-specific options
};

std::vector<taxonomy::GraspType> ParseGraspTypes(const std::string& text) {
  std::vector<taxonomy::GraspType> types;
  if (text.empty()) return types;
  std::stringstream ss(text);
  std::string name;
  while (std::getline(ss, name, ',')) {
    const std::optional<taxonomy::GraspType> t = taxonomy::ParseGraspType(name);
    if (!t) {
      throw UsageError("--grasp-type: unknown grasp type '" + name +
                       "' (pinch, thumb_supported_pinch, spherical, palm_supported_pinch)");
    }
    types.push_back(*t);
  }
  return types;
}

planning::PlanResult RunRandomPlanner(const PlanRequest& r, nlohmann::json* settings) {
  planning::RandomPlannerOptions o;
  o.grasp_types = r.grasp_types;
  o.trials_per_type = r.args->trials;
  o.max_rounds = r.args->rounds;
  o.perturbation = r.args->perturbation;
  o.j_threshold = r.args->j_threshold;
  o.time_limit_ms = r.time_limit_ms;
  o.max_evaluations = r.max_evaluations;
  o.seed = r.seed;
  o.quality = r.quality;
  o.acceptance.table = r.table;
  o.acceptance.z_table = r.z_table;
  std::string error;
  if (!o.IsValid(&error)) throw UsageError("plan --planner random: " + error);
  (*settings)["trials_per_type"] = o.trials_per_type;
  (*settings)["max_rounds"] = o.max_rounds;
  (*settings)["perturbation"] = o.perturbation;
  (*settings)["j_threshold"] = o.j_threshold;
  return planning::PlanRandom(*r.object, r.primitive, *r.hand, o);
}

// ---- optimize planner (owned by the optimisation engineer, issue 6) ----
planning::PlanResult RunOptimizePlanner(const PlanRequest& r, nlohmann::json* settings) {
  planning::SynthesisOptions o;
  o.friction = r.quality.friction;
  o.cone_edges = r.quality.cone_edges;
  o.grasp_types = r.grasp_types;
  o.time_limit_ms = r.time_limit_ms;
  o.max_evaluations = r.max_evaluations;
  o.seed = r.seed;
  o.table = r.table;
  std::string error;
  if (!o.IsValid(&error)) throw UsageError("plan --planner optimize: " + error);
  (*settings)["nlopt_algorithm"] = std::string(opt::NloptAlgorithmName(o.nlopt_algorithm));
  (*settings)["ipopt_stage"] = o.run_ipopt_stage;
  planning::SynthesisResult result = planning::BestGrasp(*r.object, r.primitive, *r.hand, o);
  return std::move(result.plan);
}
// ---- end of the optimize planner ----

// The planner switch.
planning::PlanResult RunPlanner(const std::string& planner, const PlanRequest& request,
                                nlohmann::json* settings) {
  if (planner == "random") return RunRandomPlanner(request, settings);
  if (planner == "optimize") return RunOptimizePlanner(request, settings);
  throw UsageError("--planner: unknown planner '" + planner + "' (optimize, random)");
}

void RunPlan(const PlanArgs& a, ExitCode* code) {
  if (a.planner != "random" && a.planner != "optimize") {
    throw UsageError("--planner: unknown planner '" + a.planner + "' (optimize, random)");
  }
  if (!(a.friction >= 0 && std::isfinite(a.friction))) {
    throw UsageError("--friction: must be a finite number >= 0");
  }
  if (a.cone_edges < 3) throw UsageError("--cone-edges: must be >= 3");
  if (!(a.time_limit_ms >= 0 && std::isfinite(a.time_limit_ms))) {
    throw UsageError("--time-limit-ms: must be >= 0 (0 = no limit)");
  }
  if (a.max_evaluations < 0) throw UsageError("--max-evaluations: must be >= 0 (0 = no limit)");
  const std::vector<taxonomy::GraspType> types = ParseGraspTypes(a.grasp_types);

  const meshes::ObjectModel object = meshes::LoadObject(a.object);
  const kinematics::HandModel hand = kinematics::LoadHand(a.hand);

  PlanRequest r;
  r.object = &object;
  r.hand = &hand;
  if (object.analytic()) {
    r.primitive = *object.analytic();
    r.fit_score = 1.0;
  } else {
    meshes::FitResult fit;
    try {
      fit = meshes::FitPrimitive(object);
    } catch (const std::invalid_argument& e) {  // e.g. a flat mesh: name the file (contract §4)
      throw UsageError("object '" + a.object + "': " + e.what());
    }
    r.primitive = fit.best;
    r.fit_score = fit.fit_score;
  }
  for (taxonomy::GraspType t : types) {
    if (!taxonomy::IsAllowed(t, r.primitive.shape)) {
      throw UsageError("--grasp-type: " + std::string(taxonomy::GraspTypeName(t)) +
                       " is not allowed for the object's primitive (" +
                       meshes::PrimitiveName(r.primitive.shape) + ", paper Table 2)");
    }
  }
  r.grasp_types = types;
  r.quality.friction = a.friction;
  r.quality.cone_edges = a.cone_edges;
  r.time_limit_ms = a.time_limit_ms;
  r.max_evaluations = a.max_evaluations;
  r.seed = a.seed;
  r.table = a.table;
  r.z_table = object.bounds().min().z();
  r.args = &a;

  const std::vector<taxonomy::GraspType> tried =
      types.empty() ? taxonomy::AllowedGraspTypes(r.primitive.shape) : types;
  nlohmann::json settings = {
      {"friction", a.friction},
      {"cone_edges", a.cone_edges},
      {"seed", a.seed},
      {"time_limit_ms", a.time_limit_ms > 0 ? nlohmann::json(a.time_limit_ms) : nullptr},
      {"max_evaluations", a.max_evaluations > 0 ? nlohmann::json(a.max_evaluations) : nullptr},
      {"table", a.table},
      {"grasp_types", nlohmann::json::array()}};
  for (taxonomy::GraspType t : tried) {
    settings["grasp_types"].push_back(std::string(taxonomy::GraspTypeName(t)));
  }
  if (a.table) settings["z_table"] = r.z_table;

  const planning::PlanResult result = RunPlanner(a.planner, r, &settings);

  json::PlanJsonContext context;
  context.hand_name = a.hand;
  context.planner = a.planner;
  context.settings = settings;
  context.primitive = r.primitive;
  context.fit_score = r.fit_score;
  const nlohmann::json plan = json::PlanResultToJson(result, object, hand, context);
  WriteOutput(a.out, json::Dump(plan));
  if (!a.html.empty()) WriteOutput(a.html, json::GraspPageHtml(plan, object, &hand));
  code->value = result.status == planning::PlanStatus::kSuccess ? 0 : 1;
}

}  // namespace

void AddPlanCommand(CLI::App& app, ExitCode* code) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan the best grasp of an object (contract §7)");
  cmd->add_option("OBJECT", a->object, "Mesh file (OBJ, STL, PLY) or primitive spec")->required();
  cmd->add_option("--hand", a->hand, "Hand: barrett8, bh282, bh280 or a description JSON")
      ->capture_default_str();
  cmd->add_option("--planner", a->planner, "optimize or random")->capture_default_str();
  cmd->add_option("--grasp-type", a->grasp_types,
                  "pinch|thumb_supported_pinch|spherical|palm_supported_pinch (or a comma list); "
                  "default: all Table 2 allows for the object's primitive");
  cmd->add_option("--friction", a->friction, "Friction coefficient mu")->capture_default_str();
  cmd->add_option("--cone-edges", a->cone_edges, "Friction cone edges m")->capture_default_str();
  cmd->add_option("--time-limit-ms", a->time_limit_ms, "Wall-time budget [ms], 0 = none")
      ->capture_default_str();
  cmd->add_option("--max-evaluations", a->max_evaluations,
                  "Budget of quality evaluations, 0 = none")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Random seed (same seed, same answer)")->capture_default_str();
  cmd->add_flag("--table", a->table,
                "The object rests on the plane z = min z of the mesh; the hand stays above it");
  cmd->add_option("--out", a->out, "Write the JSON here (atomically) instead of stdout");
  cmd->add_option("--html", a->html, "Also write a self-contained viewer page here");
  cmd->add_option("--trials", a->trials, "random: N, evaluations per grasp type and round")
      ->capture_default_str();
  cmd->add_option("--rounds", a->rounds, "random: passes over the grasp types")
      ->capture_default_str();
  cmd->add_option("--perturbation", a->perturbation,
                  "random: perturbation std. dev., fraction of each parameter's range")
      ->capture_default_str();
  cmd->add_option("--j-threshold", a->j_threshold, "random: J below this is too marginal")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", a->quiet, "No progress lines on stderr (shown only on a terminal)");
  cmd->footer(kPlanFooter);
  cmd->callback([a, code]() {
    try {
      Progress(a->quiet,
               "planning " + a->object + " with " + a->hand + " (" + a->planner + " planner)...");
      RunPlan(*a, code);
      Progress(a->quiet, std::string("plan ") + (code->value == 0 ? "found" : "not found") +
                             (a->out.empty() ? "" : ", wrote " + a->out));
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  });
}

}  // namespace trigrasp::cli

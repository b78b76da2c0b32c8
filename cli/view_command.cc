// `trigrasp view GRASP.json [--out PAGE.html]`: writes the grasp viewer page for a plan.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "dataset/grasp_file.h"
#include "json/dataset_json.h"
#include "json/viewer_page.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"

namespace trigrasp::cli {

namespace {

struct ViewArgs {
  std::string plan_path;
  std::string object;
  std::string title;
  CommonArgs common;
};

// A grasp file of a dataset (`trigrasp batch`): its grasp set on one page, with a selector.
std::string DatasetPage(const ViewArgs& args, const json::GraspPageOptions& options) {
  const dataset::GraspFile file = dataset::ReadGraspFile(args.plan_path);
  meshes::MeshLoadOptions load;
  load.scale = file.object_scale;
  const meshes::ObjectModel object =
      meshes::LoadObject(args.object.empty() ? file.object_source : args.object, load);
  const kinematics::HandModel hand = kinematics::LoadHand(file.hand);
  return json::GraspPageHtml(json::GraspFileToJson(file), object, &hand, options);
}

bool IsHdf5(const std::string& path) {
  static const char kSignature[] = "\x89HDF\r\n\x1a\n";
  char head[8] = {};
  std::ifstream in(path, std::ios::binary);
  return in.read(head, 8) && std::equal(head, head + 8, kSignature);
}

void RunView(const ViewArgs& args) {
  if (args.plan_path != "-" && IsHdf5(args.plan_path)) {
    json::GraspPageOptions options;
    options.title = args.title;
    std::string page;
    try {
      page = DatasetPage(args, options);
    } catch (const std::invalid_argument& e) {
      throw UsageError("'" + args.plan_path + "': " + e.what());
    }
    const std::string out =
        args.common.out.empty()
            ? std::filesystem::path(args.plan_path).replace_extension(".html").string()
            : args.common.out;
    WriteOutput(out, page);
    if (!args.common.quiet && out != "-") std::cerr << "trigrasp view: wrote " << out << '\n';
    return;
  }
  nlohmann::json plan;
  try {
    plan = nlohmann::json::parse(ReadTextFile(args.plan_path));
  } catch (const nlohmann::json::exception& e) {  // parse_error, also out_of_range (1e999)
    throw UsageError("'" + args.plan_path + "' is not JSON: " + e.what());
  }
  if (!plan.is_object()) throw UsageError("'" + args.plan_path + "': expected a plan object");
  if (!args.object.empty()) {
    if (plan.contains("object") && !plan["object"].is_object()) {
      throw UsageError("'" + args.plan_path + "': \"object\" must be an object");
    }
    plan["object"]["source"] = args.object;
  }
  std::string out = args.common.out;
  if (out.empty()) {
    if (args.plan_path == "-") {
      out = "-";
    } else {
      out = std::filesystem::path(args.plan_path).replace_extension(".html").string();
    }
  }
  std::string base_dir;
  if (args.plan_path != "-") {
    base_dir = std::filesystem::path(args.plan_path).parent_path().string();
  }
  json::GraspPageOptions options;
  options.title = args.title;
  std::string page;
  try {
    page = json::GraspPageHtml(plan, base_dir, options);
  } catch (const std::invalid_argument& e) {
    throw UsageError("'" + args.plan_path + "': " + e.what());
  } catch (const nlohmann::json::exception& e) {  // a field of the wrong JSON type
    throw UsageError("'" + args.plan_path + "': " + e.what());
  }
  WriteOutput(out, page);
  if (!args.common.quiet && out != "-") std::cerr << "trigrasp view: wrote " << out << '\n';
}

}  // namespace

void AddViewCommand(CLI::App& app, ExitCode* code) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view", "Write a self-contained HTML page that shows a planned grasp in 3-D");
  cmd->add_option("GRASP", args->plan_path,
                  "Plan JSON written by `trigrasp plan` (- = stdin), or a grasp file (.h5) of a "
                  "`trigrasp batch` dataset")
      ->required();
  cmd->add_option("--object", args->object,
                  "Object to draw instead of the plan's object.source (mesh file or spec)");
  cmd->add_option("--title", args->title, "Page heading (default: trigrasp: <object name>)");
  AddCommonOptions(
      cmd, &args->common,
      "The page shows the object, the posed hand, the contacts with their friction cones, the\n"
      "virtual primitive, and the grasp type, J, epsilon and status; drag to orbit, wheel to\n"
      "zoom. three.js is bundled into the page: opening it fetches nothing. --out defaults to\n"
      "GRASP with .html (- = stdout).\n\n"
      "A plan with a grasp set (--num-grasps) or a dataset grasp file shows every grasp, with a\n"
      "selector (#grasp=N in the page address opens grasp N, 0 = the best).",
      "  trigrasp plan cylinder:0.03,0.12 --out grasp.json\n"
      "  trigrasp view grasp.json --out grasp.html\n"
      "  trigrasp view data/000003-013_apple-barrett8.h5\n");
  cmd->callback([args, code]() {
    RunView(*args);
    code->value = 0;
  });
}

}  // namespace trigrasp::cli

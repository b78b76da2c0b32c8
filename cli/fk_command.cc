// `trigrasp fk --hand HAND --joints JSON` (contract §4): every link's pose and every pad's point
// and normal in the hand base frame (the URDF root link).

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "json/kinematics_json.h"
#include "json/output.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_model.h"

namespace trigrasp::cli {

namespace {

struct FkArgs {
  std::string hand = "barrett8";
  std::string joints = "{}";
  CommonArgs common;
};

void RunFk(const FkArgs& args, ExitCode* code) {
  const kinematics::HandModel hand = kinematics::LoadHand(args.hand);
  // What the loader had to assume (e.g. q = 0 outside a joint's limits): one line each.
  for (const std::string& w : hand.warnings()) std::cerr << "trigrasp fk: warning: " << w << "\n";
  // --joints is inline JSON (starts with '{' or '['), or else a file name ("-" = stdin).
  std::string text = args.joints;
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || (text[first] != '{' && text[first] != '[')) {
    text = ReadTextFile(args.joints);
  }
  nlohmann::json joints;
  try {
    joints = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError("--joints: invalid JSON (" + std::string(e.what()) + ")");
  }
  const Eigen::VectorXd q = json::ParseHandJoints(hand, joints);
  kinematics::HandData data(hand);
  kinematics::ForwardKinematics(hand, q, &data, kinematics::FkLevel::kPoses);
  WriteOutput(args.common.out, json::Dump(json::HandFkJson(hand, data)));
  code->value = 0;
}

}  // namespace

void AddFkCommand(CLI::App& app, ExitCode* code) {
  auto args = std::make_shared<FkArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fk", "Forward kinematics: link poses and pads in the hand base frame (JSON)");
  cmd->add_option("--hand", args->hand,
                  "Bundled hand (barrett8, bh282, bh280, sdh, kg3) or a hand description JSON file")
      ->capture_default_str();
  cmd->add_option("--joints", args->joints,
                  "JSON object {joint_name: value} (radians/metres; any URDF joint, missing = 0), "
                  "or a file holding it ('-' = stdin)")
      ->capture_default_str();
  AddCommonOptions(
      cmd, &args->common,
      "Prints {\"hand\", \"root_link\", \"joints\", \"links\": {name: {\"position\", "
      "\"quaternion\" [w,x,y,z]}}, \"pads\": {...}} in the hand base frame (the URDF root link).\n"
      "Exit codes: 0 done, 2 bad input (one line on stderr).",
      "  trigrasp fk --hand bh282 --joints '{\"bh_j11_joint\": 0.5, \"bh_j12_joint\": 1.0}'\n");
  cmd->callback([args, code] { RunFk(*args, code); });
}

}  // namespace trigrasp::cli

// `trigrasp quality FILE.json|-`: ray-shooting force closure, J, epsilon and volume of one grasp
// given as contacts (contract §5).
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "json/output.h"
#include "json/quality_json.h"

namespace trigrasp::cli {

namespace {

constexpr const char* kQualityFooter =
    R"(Input (contract §5; defaults shown, only "contacts" is required):
  { "contacts": [ {"point": [x,y,z], "normal": [nx,ny,nz]}, ... ],   normals point INTO the object
    "friction": 0.5, "cone_edges": 8,
    "contact_model": "point_with_friction",   or "frictionless", "soft_finger"
    "torsional_friction": 0.0,                soft_finger only [m]
    "center": [0,0,0], "torque_scale": max |p_i - center| }
Output: {"force_closure", "J" (null = +inf), "J_normalized", "epsilon", "volume", "s", "d"}
Exit codes: 0 evaluated (force closure or not), 2 bad input (one line on stderr).
)";

constexpr const char* kQualityExample =
    R"(  # three fingers at 0, 100 and 240 degrees on a 3 cm sphere, mu = 0.5
  echo '{"contacts": [{"point": [0.03, 0, 0], "normal": [-1, 0, 0]},
     {"point": [-0.0052094, 0.0295442, 0], "normal": [0.1736482, -0.9848078, 0]},
     {"point": [-0.015, -0.0259808, 0], "normal": [0.5, 0.8660254, 0]}]}' | trigrasp quality -
)";

struct QualityArgs {
  std::string input;
  CommonArgs common;
};

}  // namespace

void AddQualityCommand(CLI::App& app, ExitCode* code) {
  auto args = std::make_shared<QualityArgs>();
  CLI::App* cmd = app.add_subcommand(
      "quality", "Evaluate one grasp given as contacts: force closure, J, epsilon, volume");
  cmd->add_option("FILE", args->input, "Grasp JSON file ('-' = stdin)")->required();
  AddCommonOptions(cmd, &args->common, kQualityFooter, kQualityExample);
  cmd->callback([args, code]() {
    const std::string source = args->input == "-" ? "<stdin>" : args->input;
    const std::string text = ReadTextFile(args->input);
    nlohmann::json result;
    try {
      result = json::EvaluateQualityRequest(json::ParseQualityRequestText(text));
    } catch (const UsageError& e) {
      throw UsageError(source + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      throw UsageError(source + ": " + e.what());
    }
    WriteOutput(args->common.out, json::Dump(result));
    code->value = 0;
  });
}

}  // namespace trigrasp::cli

// `trigrasp info OBJECT`: mesh statistics, center, torque scale, bounds, warnings (contract §4).
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/meshes_json.h"
#include "meshes/object_model.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kInfoFooter =
    R"(OBJECT: a mesh file (.obj, .stl, .ply), a primitive spec (box:sx,sy,sz  sphere:r
  cylinder:r,h  cone:rb,rt,h, metres), 'cup', 'flask', or a bundled YCB name (e.g. 013_apple).
Output: {"source", "triangles", "vertices", "watertight", "closed", "center", "torque_scale",
  "bounds": {"min", "max"}, "volume", "surface_area", "principal_axes", "shells",
  "boundary_edges", "non_manifold_edges", "inconsistent_edges", "self_intersections",
  "degenerate_dropped", "warnings", "analytic"}
Files are taken as metres; a bounding box diagonal over 2 m or largest extent under 5 mm is
refused unless --scale is given (e.g. --scale 0.001 for millimetres).
Example:
  trigrasp info meshes/data/ycb/013_apple.obj
Exit codes: 0 done, 2 bad input (one line on stderr).
)";

struct InfoArgs {
  std::string object;
  std::string out;
  double scale = 0;
};

}  // namespace

void AddInfoCommand(CLI::App& app, ExitCode* code) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Mesh statistics: triangles, vertices, watertight, center, torque_scale, bounds");
  cmd->add_option("OBJECT", args->object, "Mesh file, primitive spec, cup, flask")->required();
  cmd->add_option("--scale", args->scale,
                  "Multiply mesh coordinates by this factor (> 0); disables the unit check");
  cmd->add_option("--out", args->out, "Write the JSON here (atomically) instead of stdout");
  cmd->footer(kInfoFooter);
  cmd->callback([args, cmd, code]() {
    if (cmd->count("--scale") > 0 && !(args->scale > 0)) {
      throw UsageError("--scale must be > 0, got " + std::to_string(args->scale));
    }
    meshes::MeshLoadOptions options;
    options.scale = args->scale;
    const meshes::ObjectModel object = meshes::LoadObject(args->object, options);
    WriteOutput(args->out, Dump(ObjectInfoToJson(object)));
    code->value = 0;
  });
}

}  // namespace trigrasp::cli

// `trigrasp info OBJECT`: mesh statistics, center, torque scale, bounds, warnings (contract §4).
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/object_args.h"
#include "json/meshes_json.h"
#include "json/output.h"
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
Exit codes: 0 done, 2 bad input (one line on stderr).
)";

}  // namespace

void AddInfoCommand(CLI::App& app, ExitCode* code) {
  auto args = std::make_shared<ObjectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Mesh statistics: triangles, vertices, watertight, center, torque_scale, bounds");
  AddObjectArgs(cmd, args.get(), kInfoFooter, "  trigrasp info 013_apple --out apple_info.json\n");
  cmd->callback([args, cmd, code]() {
    const meshes::ObjectModel object = LoadObjectFromArgs(*cmd, *args);
    WriteOutput(args->common.out, json::Dump(json::ObjectInfoToJson(object)));
    code->value = 0;
  });
}

}  // namespace trigrasp::cli

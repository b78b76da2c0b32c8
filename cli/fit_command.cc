// `trigrasp fit OBJECT`: the enclosing virtual primitive of an object (contract §6).
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/object_args.h"
#include "json/meshes_json.h"
#include "json/output.h"
#include "meshes/object_model.h"
#include "meshes/primitive_fit.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kFitFooter =
    R"(OBJECT: a mesh file (.obj, .stl, .ply), a primitive spec (box:sx,sy,sz  sphere:r
  cylinder:r,h  cone:rb,rt,h, metres), 'cup', 'flask', or a bundled YCB name (e.g. 013_apple).
Output (contract §6): {"primitive": "box"|"sphere"|"cylinder"|"cone", "dimensions": {...},
  "pose": {"position": [3], "quaternion": [w,x,y,z]}, "fit_score",
  "candidates": [{"primitive", "fit_score", "dimensions", "pose", "volume_ratio",
  "rms_distance"}, ...]}; the primitive's axis is its local z, the pose is in the mesh frame.
fit_score = (hull volume / primitive volume) * exp(-rms distance from the primitive's surface
  to the hull / primitive circumradius), in (0, 1]. The simplest class (sphere < cylinder <
  box < cone) within 0.03 of the best score is chosen; a cone only if it tapers by >= 20 %.
Exit codes: 0 done, 2 bad input (one line on stderr).
)";

}  // namespace

void AddFitCommand(CLI::App& app, ExitCode* code) {
  auto args = std::make_shared<ObjectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fit", "The virtual primitive (box, sphere, cylinder, cone) enclosing an object");
  AddObjectArgs(cmd, args.get(), kFitFooter,
                "  trigrasp fit meshes/data/ycb/005_tomato_soup_can.obj --out can_fit.json\n");
  cmd->callback([args, cmd, code]() {
    const meshes::ObjectModel object = LoadObjectFromArgs(*cmd, *args);
    meshes::FitResult fit;
    try {
      fit = meshes::FitPrimitive(object);
    } catch (const std::invalid_argument& e) {
      throw UsageError("object '" + args->object + "': " + e.what());
    }
    WriteOutput(args->common.out, json::Dump(json::FitResultToJson(fit)));
    code->value = 0;
  });
}

}  // namespace trigrasp::cli

#pragma once
// The OBJECT / --scale / --out arguments shared by the commands that read one object (info, fit).

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "cli/common.h"
#include "meshes/object_model.h"

namespace trigrasp::cli {

struct ObjectArgs {
  std::string object;
  double scale = 0;
  CommonArgs common;
};

/// Adds OBJECT, --scale and the common options (footer: `details` and `example`) to `cmd`.
inline void AddObjectArgs(CLI::App* cmd, ObjectArgs* args, const std::string& details,
                          const std::string& example) {
  cmd->add_option("OBJECT", args->object, "Mesh file, primitive spec, cup, flask")->required();
  cmd->add_option("--scale", args->scale,
                  "Multiply mesh coordinates by this factor (> 0); disables the unit check");
  AddCommonOptions(cmd, &args->common, details, example);
}

/// Loads the object the arguments name; a given --scale must be > 0 (UsageError otherwise).
inline meshes::ObjectModel LoadObjectFromArgs(const CLI::App& cmd, const ObjectArgs& args) {
  if (cmd.count("--scale") > 0 && !(args.scale > 0)) {
    throw UsageError("--scale must be > 0, got " + std::to_string(args.scale));
  }
  meshes::MeshLoadOptions options;
  options.scale = args.scale;
  return meshes::LoadObject(args.object, options);
}

}  // namespace trigrasp::cli

#pragma once
/// @file
/// The objects of a batch: from manifest files, folders, glob patterns or single objects, in a
/// fixed order, and the deterministic shards of that list.

#include <string>
#include <vector>

namespace trigrasp::dataset {

/// One object of a batch.
struct ObjectEntry {
  int index = 0;       ///< Position in the whole object list (0-based): fixes its shard and file.
  std::string source;  ///< What meshes::LoadObject is given (path, spec or bundled name).
  std::string name;    ///< Short name for file names: the file stem, or the sanitised spec.
  double scale = 0;    ///< Scale for a mesh file (meshes::MeshLoadOptions::scale); 0 = none.

  bool operator==(const ObjectEntry& o) const {
    return index == o.index && source == o.source && name == o.name && scale == o.scale;
  }
};

/// @brief Objects of a manifest file: one object per line, `SOURCE` or `SOURCE SCALE` (the last
/// whitespace-separated token is a scale when it is a positive finite number); blank lines and
/// lines starting with `#` are skipped. A relative SOURCE naming a file beside the manifest is
/// resolved against the manifest's folder; anything else (a primitive spec, a bundled name, a
/// path relative to the working folder) is kept as written. Indices run from `first_index`.
/// @throws std::invalid_argument naming the file (unreadable) or the line (e.g. "objects.txt:3:
///   scale -1 is not a positive number").
std::vector<ObjectEntry> ReadManifest(const std::string& path, int first_index = 0);

/// @brief Objects named on a command line, in order: a folder gives its mesh files (.obj, .stl,
/// .ply, any case; not recursive) sorted by name; an argument with `*`, `?` or `[` is a glob
/// pattern (glob(3), sorted); anything else is one object as written.
/// @throws std::invalid_argument when a folder holds no mesh file or a pattern matches nothing.
std::vector<ObjectEntry> ExpandObjects(const std::vector<std::string>& arguments,
                                       int first_index = 0);

/// A slice of the object list: shard `index` of `count` (0 <= index < count).
struct Shard {
  int index = 0;
  int count = 1;
  bool operator==(const Shard& o) const { return index == o.index && count == o.count; }
};

/// @brief Parses "i/N" (0 <= i < N).
/// @throws std::invalid_argument "shard: ..." otherwise.
Shard ParseShard(const std::string& text);

/// @brief The shard of a Slurm array task: SLURM_ARRAY_TASK_ID minus SLURM_ARRAY_TASK_MIN (0 when
/// unset) of SLURM_ARRAY_TASK_COUNT, from the given values (empty when the variable is unset).
/// @return false when no array task is given (id or count empty).
/// @throws std::invalid_argument naming the variable when a value is malformed or the step is
/// not 1.
bool ShardFromSlurm(const std::string& task_id, const std::string& task_count,
                    const std::string& task_min, const std::string& task_step, Shard* shard);

/// The entries of `shard`: those whose index modulo shard.count is shard.index, in order.
std::vector<ObjectEntry> SelectShard(const std::vector<ObjectEntry>& objects, const Shard& shard);

/// A name safe in file names: letters, digits, '.', '-' and '_' kept, anything else '_'.
std::string SafeName(const std::string& text);

}  // namespace trigrasp::dataset

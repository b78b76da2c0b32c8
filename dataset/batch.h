#pragma once
/// @file
/// Batch generation of a grasp dataset: objects × hands → one grasp file per (object, hand) in a
/// dataset folder, with its index (index.csv) and run description (dataset.json).
///
/// Work runs on `threads` worker threads, one object at a time per thread (the object is
/// loaded, fitted and given its acceleration structures once and planned for every hand; hands
/// are loaded once and shared). Each grasp file is written atomically, and the index is
/// rewritten atomically after every finished object, so a killed run loses only the objects in
/// flight; running the same batch again resumes: objects the index lists as finished (and whose
/// file exists) are skipped, anything else is redone. A folder made with other settings, another
/// shard or another object list (other than one extended at its end) is refused. A failure of
/// one object (unreadable mesh, failed fit, ...) is recorded in the index with its reason and
/// does not stop the run. Same seed, same grasps: every (object, hand) is planned with the
/// batch's seed, so a sharded run equals a single-process run grasp for grasp.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dataset/batch_index.h"
#include "dataset/grasp_file.h"
#include "dataset/manifest.h"
#include "planning/planner.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::dataset {

/// What a batch does; every field but `threads` and `out_dir` is part of the dataset's
/// identity (BatchSettings) and must match when a folder is resumed.
struct BatchOptions {
  std::string out_dir;                           ///< The dataset folder (created if needed).
  std::vector<std::string> hands{"barrett8"};    ///< Bundled names or description paths.
  planning::PlannerOptions planner;              ///< Planner and its knobs.
  int num_grasps = 64;                           ///< K per (object, hand).
  planning::DiversityOptions diversity;          ///< Grasp-set diversity rule.
  std::vector<taxonomy::GraspType> grasp_types;  ///< Empty: Table 2 per object.
  quality::QualityOptions quality;               ///< Friction, cone edges, contact model.
  bool table = false;                            ///< Each object rests on a table.
  planning::Budget budget;                       ///< Per (object, hand).
  std::uint64_t seed = 1;                        ///< Every plan's seed.
  /// Replay every grasp in physics (ValidationOptions defaults) and store the verdict and the
  /// largest push held (physics::PushLadder).
  bool validate = false;
  /// With `validate`: end a push stage once the grasp is at rest
  /// (physics::ValidationOptions::rest_stop).
  bool rest_stop = false;
  Shard shard;      ///< The slice of the object list this run does.
  int threads = 0;  ///< Worker threads; 0 = the CPUs this process may run on.
  /// Checks every field; on failure writes "field: problem" into *error.
  bool IsValid(std::string* error) const;
};

/// @brief The settings that make a dataset (stored in every grasp file's /settings and in
/// dataset.json): planner, num_grasps, diversity, grasp types, quality, table, budget, seed,
/// validation and the planner's knobs.
Attributes BatchSettings(const BatchOptions& options);

/// Progress of a running batch (after each finished object).
struct BatchProgress {
  int objects_done = 0;     ///< In this run and finished earlier (resumed).
  int objects_total = 0;    ///< In this shard.
  int objects_skipped = 0;  ///< Finished by an earlier run.
  int failures = 0;         ///< (object, hand) pairs with status "error".
  long grasps = 0;          ///< Grasps written in this run.
  double elapsed_s = 0;     ///< Since this run started.
  double eta_s = 0;         ///< Estimated time to the end (0 when unknown).
};

/// What a batch did.
struct BatchSummary {
  int objects = 0;          ///< In this shard.
  int objects_skipped = 0;  ///< Finished by an earlier run.
  int objects_planned = 0;  ///< Planned by this run.
  int failures = 0;         ///< (object, hand) pairs with status "error" (all runs).
  long grasps_written = 0;  ///< Grasps in the files this run wrote.
  long grasps_total = 0;    ///< Grasps in the whole dataset folder.
  double elapsed_s = 0;
  int threads = 0;  ///< Worker threads used.
  /// "" or what the resume noticed (e.g. the folder was begun by another trigrasp build).
  std::string note;
  std::vector<IndexRow> index;  ///< The final index.
};

/// @brief Runs (or resumes) a batch over `objects` (the whole list; options.shard selects).
/// @param[in] on_progress called after each finished object, from a worker thread, serialised.
/// @throws std::invalid_argument on bad options, an unloadable hand, or a folder made with
///   other settings / shard / objects (the message names what differs); std::runtime_error when
///   the folder cannot be written or is in use by another batch.
BatchSummary RunBatch(const std::vector<ObjectEntry>& objects, const BatchOptions& options,
                      const std::function<void(const BatchProgress&)>& on_progress = {});

/// File name of an (object, hand) grasp file: "<index, 6 digits>-<object name>-<hand name>.h5".
std::string GraspFileName(const ObjectEntry& object, const std::string& hand);

/// @brief Joins shard folders into `out_dir`: every shard must have the same settings and a
/// distinct shard of the same object list; grasp files are hard-linked (copied across
/// filesystems) and the index is the union, sorted by object. Refuses a shard that is not
/// complete (an object of its slice missing from its index).
/// @throws std::invalid_argument naming the shard and what differs; std::runtime_error on I/O.
BatchSummary MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir);

}  // namespace trigrasp::dataset

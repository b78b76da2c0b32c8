#pragma once
// A dataset folder while a batch runs in it: the lock, the run description (dataset.json), the
// resume decisions, and the reading of finished folders for merging.

#include <string>
#include <vector>

#include "dataset/batch_index.h"
#include "dataset/grasp_file.h"
#include "dataset/manifest.h"

namespace trigrasp::dataset::internal {

/// dataset.json: what made a dataset folder.
struct RunDescription {
  Attributes settings;
  Attributes versions;  ///< Of the build that began the folder.
  Shard shard;
  std::vector<ObjectEntry> objects;  ///< The shard's objects, in order.
};

/// Reads dir/dataset.json. @throws std::invalid_argument naming the file when malformed.
RunDescription ReadRunDescription(const std::string& dir);
/// Writes dir/dataset.json atomically.
void WriteRunDescription(const std::string& dir, const RunDescription& run);

/// "" when equal, else the first difference ("num_grasps: 32 in the folder, 64 now").
std::string CompareAttributes(const Attributes& folder, const Attributes& now);

/// Holds a dataset folder for one batch run (an exclusive flock on dir/.lock, released by the
/// destructor or by the process ending, also when it is killed).
class BatchFolder {
 public:
  /// Creates the folder if needed, locks it, removes temporaries of killed runs, and checks or
  /// writes dataset.json.
  /// @throws std::invalid_argument when the folder was made with other settings, another shard,
  ///   or an object list that the given one does not extend; std::runtime_error when it cannot
  ///   be created or another batch holds it.
  BatchFolder(const std::string& dir, const Attributes& settings, const Attributes& versions,
              const Shard& shard, const std::vector<ObjectEntry>& objects);
  ~BatchFolder();
  BatchFolder(const BatchFolder&) = delete;
  BatchFolder& operator=(const BatchFolder&) = delete;

  /// Rows of the previous runs that stay: a listed object and hand, not an error, file present.
  const std::vector<IndexRow>& finished() const { return finished_; }
  /// Whether every hand of `object` is among finished().
  bool IsFinished(const ObjectEntry& object, const std::vector<std::string>& hands) const;
  std::string index_path() const { return dir_ + "/index.csv"; }
  /// What the resume noticed ("" when nothing).
  const std::string& note() const { return note_; }

 private:
  std::string dir_;
  int lock_fd_ = -1;
  std::vector<IndexRow> finished_;
  std::string note_;
};

}  // namespace trigrasp::dataset::internal

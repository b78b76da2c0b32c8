#pragma once
/// @file
/// The index of a dataset folder (`index.csv`): one row per (object, hand) that a batch
/// finished, with its outcome and file. CSV (RFC 4180 quoting, UTF-8, a header line), so that
/// spreadsheets, pandas and `csv` read it directly.

#include <string>
#include <vector>

namespace trigrasp::dataset {

/// One finished (object, hand).
struct IndexRow {
  int index = 0;       ///< The object's position in the batch's object list.
  std::string object;  ///< Its source, as given.
  double scale = 0;    ///< Its scale (0 = none given).
  std::string hand;    ///< Hand name or path, as given.
  /// Plan status ("success", "no_force_closure", "unreachable", "time_limit") or "error" when the
  /// object or the plan failed (bad mesh, failed fit, ...).
  std::string status;
  int num_grasps = 0;  ///< Grasps in the file.
  std::string reason;  ///< The plan's message, or the error.
  std::string file;    ///< The grasp file, relative to the dataset folder ("" on error).
  double time_s = 0;   ///< Wall time of this (object, hand), loading included.

  /// Everything but time_s (which differs between runs of the same work).
  bool SameOutcome(const IndexRow& o) const;
};

/// Column names of index.csv, in order.
inline constexpr const char* kIndexHeader =
    "index,object,scale,hand,status,num_grasps,reason,file,time_s";

/// @brief Writes the rows (sorted by index, then hand as given) atomically to `path`.
/// @throws std::runtime_error naming the path.
void WriteIndex(const std::string& path, const std::vector<IndexRow>& rows);

/// @brief Reads an index written by WriteIndex.
/// @throws std::invalid_argument naming the path and line on a malformed file.
std::vector<IndexRow> ReadIndex(const std::string& path);

}  // namespace trigrasp::dataset

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "dataset/batch.h"
#include "dataset/internal/batch_folder.h"

namespace trigrasp::dataset {

namespace fs = std::filesystem;

BatchSummary MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  const auto start = std::chrono::steady_clock::now();
  if (shard_dirs.empty()) throw std::invalid_argument("merge: no shard folders given");
  std::vector<internal::RunDescription> runs;
  std::vector<std::vector<IndexRow>> indexes;
  for (const std::string& dir : shard_dirs) {
    runs.push_back(internal::ReadRunDescription(dir));
    indexes.push_back(ReadIndex(dir + "/index.csv"));
  }
  const internal::RunDescription& first = runs.front();
  const int count = first.shard.count;
  std::map<int, size_t> by_shard;  // shard index -> position in shard_dirs
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string& dir = shard_dirs[i];
    if (std::string diff = internal::CompareAttributes(first.settings, runs[i].settings);
        !diff.empty()) {
      throw std::invalid_argument("merge: '" + dir + "' has other settings than '" +
                                  shard_dirs.front() + "' (" + diff + ")");
    }
    if (runs[i].shard.count != count) {
      throw std::invalid_argument("merge: '" + dir + "' is a shard of " +
                                  std::to_string(runs[i].shard.count) + ", '" + shard_dirs.front() +
                                  "' of " + std::to_string(count));
    }
    if (!by_shard.emplace(runs[i].shard.index, i).second) {
      throw std::invalid_argument("merge: shard " + std::to_string(runs[i].shard.index) +
                                  " given twice ('" + shard_dirs[by_shard[runs[i].shard.index]] +
                                  "', '" + dir + "')");
    }
  }
  for (int s = 0; s < count; ++s) {
    if (!by_shard.count(s)) {
      throw std::invalid_argument("merge: shard " + std::to_string(s) + " of " +
                                  std::to_string(count) + " is missing");
    }
  }

  // The whole object list; each shard must be exactly its slice of it.
  std::vector<ObjectEntry> objects;
  for (const internal::RunDescription& r : runs) {
    objects.insert(objects.end(), r.objects.begin(), r.objects.end());
  }
  std::sort(objects.begin(), objects.end(),
            [](const ObjectEntry& a, const ObjectEntry& b) { return a.index < b.index; });
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].index != static_cast<int>(i)) {
      throw std::invalid_argument("merge: the shards' objects are not one list (index " +
                                  std::to_string(objects[i].index) + " at position " +
                                  std::to_string(i) + ")");
    }
  }
  std::vector<std::string> hands;
  for (const auto& [name, value] : first.settings) {
    if (name != "hands") continue;
    const std::string& list = std::get<std::string>(value);
    for (size_t b = 0, e; b <= list.size(); b = e + 1) {
      e = std::min(list.find(',', b), list.size());
      hands.push_back(list.substr(b, e - b));
    }
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    if (!(SelectShard(objects, runs[i].shard) == runs[i].objects)) {
      throw std::invalid_argument("merge: '" + shard_dirs[i] + "' is not shard " +
                                  std::to_string(runs[i].shard.index) +
                                  " of the joint object list");
    }
    std::set<std::pair<int, std::string>> done;
    for (const IndexRow& r : indexes[i]) done.insert({r.index, r.hand});
    for (const ObjectEntry& e : runs[i].objects) {
      for (const std::string& h : hands) {
        if (!done.count({e.index, h})) {
          throw std::invalid_argument("merge: shard '" + shard_dirs[i] + "' is not finished (" +
                                      e.source + " with " + h + " is not in its index)");
        }
      }
    }
  }

  std::error_code ec;
  if (fs::exists(out_dir) && !fs::is_empty(out_dir, ec)) {
    throw std::invalid_argument("merge: '" + out_dir + "' is not empty");
  }
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) {
    throw std::runtime_error("cannot create '" + out_dir + "': " + ec.message());
  }
  BatchSummary summary;
  std::vector<IndexRow> index;
  for (size_t i = 0; i < runs.size(); ++i) {
    for (const IndexRow& r : indexes[i]) {
      if (!r.file.empty()) {
        const fs::path from = fs::path(shard_dirs[i]) / r.file, to = fs::path(out_dir) / r.file;
        fs::create_hard_link(from, to, ec);
        if (ec && !fs::copy_file(from, to, ec)) {
          throw std::runtime_error("cannot copy '" + from.string() + "' to '" + to.string() +
                                   "': " + ec.message());
        }
      }
      index.push_back(r);
      summary.failures += r.status == "error";
      summary.grasps_total += r.num_grasps;
    }
  }
  internal::WriteRunDescription(out_dir, {first.settings, first.versions, Shard{}, objects});
  WriteIndex(out_dir + "/index.csv", index);
  summary.objects = static_cast<int>(objects.size());
  summary.index = ReadIndex(out_dir + "/index.csv");
  summary.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace trigrasp::dataset

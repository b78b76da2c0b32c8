#include "dataset/internal/batch_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "dataset/internal/atomic_file.h"

namespace trigrasp::dataset::internal {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kRunFormat = "trigrasp.dataset";
constexpr int kRunFormatVersion = 1;

Json ToJson(const AttributeValue& v) {
  return std::visit([](const auto& x) { return Json(x); }, v);
}

std::string Show(const AttributeValue& v) { return ToJson(v).dump(); }

Json ToJson(const Attributes& attrs) {
  Json j = Json::object();
  for (const auto& [name, value] : attrs) j[name] = ToJson(value);
  return j;
}

Attributes AttributesFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": not an object");
  Attributes out;
  for (const auto& [name, v] : j.items()) {
    if (v.is_boolean()) {
      out.emplace_back(name, v.get<bool>());
    } else if (v.is_number_integer()) {
      out.emplace_back(name, v.get<std::int64_t>());
    } else if (v.is_number_float()) {
      out.emplace_back(name, v.get<double>());
    } else if (v.is_string()) {
      out.emplace_back(name, v.get<std::string>());
    } else {
      throw std::invalid_argument(where + "." + name + ": not a bool, number or string");
    }
  }
  return out;
}

}  // namespace

std::string CompareAttributes(const Attributes& folder, const Attributes& now) {
  for (const auto& [name, value] : now) {
    const AttributeValue* old = nullptr;
    for (const auto& [n, v] : folder) {
      if (n == name) old = &v;
    }
    if (old == nullptr) return name + ": not in the folder's settings";
    if (!(*old == value)) {
      return name + ": " + Show(*old) + " in the folder, " + Show(value) + " now";
    }
  }
  for (const auto& [name, value] : folder) {
    bool found = false;
    for (const auto& [n, v] : now) found = found || n == name;
    if (!found) return name + ": only in the folder's settings";
  }
  return "";
}

RunDescription ReadRunDescription(const std::string& dir) {
  const std::string path = dir + "/dataset.json";
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read '" + path + "': " + std::strerror(errno));
  RunDescription run;
  try {
    const Json j = Json::parse(in);
    if (j.at("format") != kRunFormat || j.at("format_version") != kRunFormatVersion) {
      throw std::invalid_argument("not a trigrasp dataset description (format, format_version)");
    }
    run.settings = AttributesFromJson(j.at("settings"), "settings");
    run.versions = AttributesFromJson(j.at("versions"), "versions");
    run.shard.index = j.at("shard").at("index").get<int>();
    run.shard.count = j.at("shard").at("count").get<int>();
    for (const Json& o : j.at("objects")) {
      ObjectEntry e;
      e.index = o.at("index").get<int>();
      e.source = o.at("source").get<std::string>();
      e.name = o.at("name").get<std::string>();
      e.scale = o.at("scale").get<double>();
      run.objects.push_back(e);
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("'" + path + "': " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("'" + path + "': " + e.what());
  }
  return run;
}

void WriteRunDescription(const std::string& dir, const RunDescription& run) {
  Json objects = Json::array();
  for (const ObjectEntry& e : run.objects) {
    objects.push_back(
        {{"index", e.index}, {"source", e.source}, {"name", e.name}, {"scale", e.scale}});
  }
  const Json j = {{"format", kRunFormat},
                  {"format_version", kRunFormatVersion},
                  {"settings", ToJson(run.settings)},
                  {"versions", ToJson(run.versions)},
                  {"shard", {{"index", run.shard.index}, {"count", run.shard.count}}},
                  {"objects", objects}};
  WriteTextAtomically(dir + "/dataset.json", j.dump(2) + "\n");
}

BatchFolder::BatchFolder(const std::string& dir, const Attributes& settings,
                         const Attributes& versions, const Shard& shard,
                         const std::vector<ObjectEntry>& objects)
    : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    throw std::runtime_error("cannot create dataset folder '" + dir + "': " + ec.message());
  }
  lock_fd_ = ::open((dir + "/.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) {
    throw std::runtime_error("cannot lock '" + dir + "': " + std::strerror(errno));
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    throw std::runtime_error("dataset folder '" + dir + "' is in use by another batch");
  }
  try {
    // Temporaries of killed runs (never renamed into place) go.
    for (const auto& e : fs::directory_iterator(dir)) {
      if (IsTemporaryName(e.path().filename().string())) fs::remove(e.path(), ec);
    }
    RunDescription now{settings, versions, shard, objects};
    if (fs::exists(dir + "/dataset.json")) {
      const RunDescription was = ReadRunDescription(dir);
      if (std::string diff = CompareAttributes(was.settings, settings); !diff.empty()) {
        throw std::invalid_argument("dataset folder '" + dir + "' was made with other settings (" +
                                    diff + "); use another folder");
      }
      if (!(was.shard == shard)) {
        throw std::invalid_argument(
            "dataset folder '" + dir + "' holds shard " + std::to_string(was.shard.index) + "/" +
            std::to_string(was.shard.count) + ", not " + std::to_string(shard.index) + "/" +
            std::to_string(shard.count));
      }
      bool prefix = was.objects.size() <= objects.size();
      for (size_t i = 0; prefix && i < was.objects.size(); ++i) {
        prefix = was.objects[i] == objects[i];
      }
      if (!prefix) {
        throw std::invalid_argument("dataset folder '" + dir +
                                    "' was made from another object list (the new list must "
                                    "begin with the folder's objects); use another folder");
      }
      if (CompareAttributes(was.versions, versions) != "") {
        note_ = "the folder was begun by another trigrasp build (" +
                CompareAttributes(was.versions, versions) + ")";
        now.versions = was.versions;
      }
      if (was.objects.size() < objects.size()) WriteRunDescription(dir, now);
    } else {
      WriteRunDescription(dir, now);
    }
    if (fs::exists(index_path())) {
      std::set<std::pair<int, std::string>> seen;
      for (const IndexRow& r : ReadIndex(index_path())) {
        if (r.status == "error" || r.file.empty()) continue;  // failures are tried again
        bool match = false;
        for (const ObjectEntry& e : objects) {
          match = match || (e.index == r.index && e.source == r.object && e.scale == r.scale);
        }
        if (!match || !fs::is_regular_file(dir + "/" + r.file)) continue;
        if (seen.insert({r.index, r.hand}).second) finished_.push_back(r);
      }
    }
  } catch (...) {
    ::close(lock_fd_);
    throw;
  }
}

BatchFolder::~BatchFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

bool BatchFolder::IsFinished(const ObjectEntry& object,
                             const std::vector<std::string>& hands) const {
  for (const std::string& hand : hands) {
    bool found = false;
    for (const IndexRow& r : finished_)
      found = found || (r.index == object.index && r.hand == hand);
    if (!found) return false;
  }
  return true;
}

}  // namespace trigrasp::dataset::internal

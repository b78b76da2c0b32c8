#include "dataset/manifest.h"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace trigrasp::dataset {
namespace {

namespace fs = std::filesystem;

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool IsMeshFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj" || ext == ".stl" || ext == ".ply";
}

// The name of an object for file names: a file's stem, else the whole source (a spec).
std::string NameOf(const std::string& source) {
  const fs::path p(source);
  if (p.has_extension() && IsMeshFile(p)) return SafeName(p.stem().string());
  return SafeName(source);
}

ObjectEntry Entry(int index, std::string source, double scale) {
  ObjectEntry e;
  e.index = index;
  e.name = NameOf(source);
  e.source = std::move(source);
  e.scale = scale;
  return e;
}

// Parses a whole token as a number; false when it is not one.
bool ParseNumber(const std::string& token, double* value) {
  if (token.empty()) return false;
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(begin, &end);
  return errno == 0 && end == begin + token.size();
}

int ParseInt(const std::string& text, const char* what) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      text.size() > 9) {
    throw std::invalid_argument(std::string(what) + ": '" + text + "' is not a whole number");
  }
  return std::stoi(text);
}

}  // namespace

std::string SafeName(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) || c == '.' || c == '-' || c == '_')) c = '_';
  }
  return out.empty() ? "_" : out;
}

std::vector<ObjectEntry> ReadManifest(const std::string& path, int first_index) {
  std::ifstream in(path);
  if (!in) {
    throw std::invalid_argument("cannot read manifest '" + path + "': " + std::strerror(errno));
  }
  const fs::path folder = fs::path(path).parent_path();
  std::vector<ObjectEntry> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    std::string source = line;
    double scale = 0;
    const size_t split = line.find_last_of(" \t");
    if (split != std::string::npos) {
      const std::string last = line.substr(split + 1);
      double value = 0;
      if (ParseNumber(last, &value)) {
        if (!(std::isfinite(value) && value > 0)) {
          throw std::invalid_argument(where + "scale " + last + " is not a positive number");
        }
        scale = value;
        source = Trim(line.substr(0, split));
      }
    }
    const fs::path beside = folder / source;
    if (fs::path(source).is_relative() && !folder.empty() && fs::is_regular_file(beside)) {
      source = beside.string();
    }
    out.push_back(Entry(first_index + static_cast<int>(out.size()), source, scale));
  }
  return out;
}

std::vector<ObjectEntry> ExpandObjects(const std::vector<std::string>& arguments, int first_index) {
  std::vector<ObjectEntry> out;
  auto add = [&](const std::string& source) {
    out.push_back(Entry(first_index + static_cast<int>(out.size()), source, 0));
  };
  for (const std::string& arg : arguments) {
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(arg, ec)) {
        if (e.is_regular_file() && IsMeshFile(e.path())) files.push_back(e.path().string());
      }
      std::sort(files.begin(), files.end());
      if (files.empty()) {
        throw std::invalid_argument("folder '" + arg + "' holds no .obj, .stl or .ply file");
      }
      for (const std::string& f : files) add(f);
    } else if (arg.find_first_of("*?[") != std::string::npos) {
      glob_t g{};
      const int rc = ::glob(arg.c_str(), 0, nullptr, &g);
      std::vector<std::string> files(g.gl_pathv, g.gl_pathv + (rc == 0 ? g.gl_pathc : 0));
      ::globfree(&g);
      if (files.empty()) throw std::invalid_argument("pattern '" + arg + "' matches no file");
      std::sort(files.begin(), files.end());
      for (const std::string& f : files) add(f);
    } else {
      add(arg);
    }
  }
  return out;
}

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos) {
    throw std::invalid_argument("shard: '" + text + "' is not of the form i/N");
  }
  Shard s;
  s.index = ParseInt(text.substr(0, slash), "shard");
  s.count = ParseInt(text.substr(slash + 1), "shard");
  if (s.count < 1 || s.index >= s.count) {
    throw std::invalid_argument("shard: '" + text + "' needs 0 <= i < N");
  }
  return s;
}

bool ShardFromSlurm(const std::string& task_id, const std::string& task_count,
                    const std::string& task_min, const std::string& task_step, Shard* shard) {
  if (task_id.empty() || task_count.empty()) return false;
  const int id = ParseInt(task_id, "SLURM_ARRAY_TASK_ID");
  const int count = ParseInt(task_count, "SLURM_ARRAY_TASK_COUNT");
  const int min = task_min.empty() ? 0 : ParseInt(task_min, "SLURM_ARRAY_TASK_MIN");
  if (!task_step.empty() && ParseInt(task_step, "SLURM_ARRAY_TASK_STEP") != 1) {
    throw std::invalid_argument("SLURM_ARRAY_TASK_STEP: " + task_step +
                                ", shards need an array with step 1 (--array=0-<N-1>)");
  }
  if (count < 1 || id < min || id - min >= count) {
    throw std::invalid_argument("SLURM_ARRAY_TASK_ID: " + task_id + " is not within " +
                                std::to_string(min) + ".." + std::to_string(min + count - 1));
  }
  shard->index = id - min;
  shard->count = count;
  return true;
}

std::vector<ObjectEntry> SelectShard(const std::vector<ObjectEntry>& objects, const Shard& shard) {
  std::vector<ObjectEntry> out;
  for (const ObjectEntry& e : objects) {
    if (e.index % shard.count == shard.index) out.push_back(e);
  }
  return out;
}

}  // namespace trigrasp::dataset

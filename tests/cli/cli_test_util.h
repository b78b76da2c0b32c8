#pragma once
// Helpers for the tests that run the `trigrasp` binary (tests/cli/):
// a private scratch folder, running the binary with captured output and wall time.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace trigrasp::testing_cli {

namespace fs = std::filesystem;

/// A folder private to one test, removed when the object goes out of scope.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    path_ = fs::path(::testing::TempDir()) / ("trigrasp_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  /// Names of every entry in the folder, sorted.
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  fs::path path_;
};

inline std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteAll(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct RunResult {
  int exit_code = -1;  ///< -1 when killed by a signal
  std::string out;
  std::string err;
  double wall_s = 0;
};

/// Runs `[prefix] trigrasp <args>` (prefix e.g. "taskset -c 0"), stdin from /dev/null, captures
/// stdout/stderr into `dir` and measures the wall time of the whole process.
inline RunResult RunTrigrasp(const ScratchDir& dir, const std::string& args,
                             const std::string& prefix = "") {
  const std::string out = dir / ".stdout", err = dir / ".stderr";
  const std::string cmd = prefix + " " + std::string(TRIGRASP_BINARY_DIR) + "/cli/trigrasp " +
                          args + " </dev/null >" + out + " 2>" + err;
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  const auto t1 = std::chrono::steady_clock::now();
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  r.wall_s = std::chrono::duration<double>(t1 - t0).count();
  fs::remove(out);
  fs::remove(err);
  return r;
}

/// Number of lines of `text` (a final line without '\n' counts).
inline int CountLines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  if (!text.empty() && text.back() != '\n') ++n;
  return n;
}

}  // namespace trigrasp::testing_cli

// The options every `trigrasp` command shares: `--help` with an example, `--out FILE` (the
// document goes to the file, nothing to stdout) and `--quiet` (nothing on stderr). The command
// list is read from `trigrasp --help`, so a new command is checked without editing this test.

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/cli_test_util.h"

namespace trigrasp::testing_cli {
namespace {

// The subcommand names of `trigrasp --help` (CLI11 lists them under "SUBCOMMANDS:" or
// "Subcommands:", one per line, indented, name first).
std::vector<std::string> Commands(const ScratchDir& dir) {
  const RunResult r = RunTrigrasp(dir, "--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> names;
  std::istringstream lines(r.out);
  std::string line;
  bool in_list = false;
  const std::regex entry(R"(^\s+([a-z][a-z0-9_-]*)\s+\S.*$)");
  while (std::getline(lines, line)) {
    if (line.find("ubcommands:") != std::string::npos ||
        line.find("UBCOMMANDS:") != std::string::npos) {
      in_list = true;
      continue;
    }
    std::smatch m;
    if (in_list && std::regex_match(line, m, entry)) names.push_back(m[1]);
  }
  return names;
}

TEST(CommonOptions, EveryCommandHelpNamesOutQuietAndAnExample) {
  ScratchDir dir("common_help");
  const std::vector<std::string> commands = Commands(dir);
  // The contract's commands at least (§4) and the viewer.
  for (const char* c : {"quality", "info", "fit", "fk", "plan", "validate", "view"}) {
    EXPECT_NE(std::find(commands.begin(), commands.end(), c), commands.end()) << c;
  }
  for (const std::string& c : commands) {
    SCOPED_TRACE(c);
    const RunResult r = RunTrigrasp(dir, c + " --help");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("--out"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--quiet"), std::string::npos) << r.out;
    // "Example:" followed by indented lines that run trigrasp.
    EXPECT_TRUE(std::regex_search(r.out, std::regex("Example:\\n\\s+[\\s\\S]*trigrasp ")))
        << "no example in\n"
        << r.out;
  }
}

// Each command run with --quiet --out: exit 0 (or 1 where "ran, found nothing" is a normal
// answer), nothing on stdout or stderr, and a JSON or HTML document in the file.
TEST(CommonOptions, EveryCommandTakesQuietAndOut) {
  ScratchDir dir("common_run");
  const std::string sphere_grasp =
      R"({"contacts": [{"point": [0.03, 0, 0], "normal": [-1, 0, 0]},
          {"point": [-0.0052094, 0.0295442, 0], "normal": [0.1736482, -0.9848078, 0]},
          {"point": [-0.015, -0.0259808, 0], "normal": [0.5, 0.8660254, 0]}]})";
  WriteAll(dir / "grasp.json", sphere_grasp);
  // A plan to validate and view (written by plan itself, first).
  const std::map<std::string, std::string> args = {
      {"quality", dir / "grasp.json"},
      {"info", "box:0.06,0.04,0.2"},
      {"fit", "box:0.06,0.04,0.2"},
      {"fk", "--hand barrett8 --joints '{}'"},
      {"plan", "sphere:0.04 --planner random --max-evaluations 40"},
      {"validate", dir / "plan.json"},
      {"view", dir / "plan.json"}};
  for (const char* c : {"plan", "quality", "info", "fit", "fk", "validate", "view"}) {
    SCOPED_TRACE(c);
    const std::string out = dir / (std::string(c) + (std::string(c) == "view" ? ".html" : ".json"));
    const std::string target = std::string(c) == "plan" ? dir / "plan.json" : out;
    const RunResult r =
        RunTrigrasp(dir, std::string(c) + " " + args.at(c) + " --quiet --out " + target);
    if (std::string(c) == "validate" && r.exit_code == 2 &&
        r.err.find("without MuJoCo") != std::string::npos) {
      continue;  // a build without MuJoCo: validate refuses every plan, checked elsewhere
    }
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.exit_code << ": " << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "");
    const std::string written = ReadAll(target);
    ASSERT_FALSE(written.empty());
    if (std::string(c) == "view") {
      EXPECT_EQ(written.rfind("<!DOCTYPE html>", 0), 0u) << written.substr(0, 80);
    } else {
      EXPECT_TRUE(nlohmann::json::parse(written, nullptr, false).is_object()) << written;
    }
  }
}

}  // namespace
}  // namespace trigrasp::testing_cli

// A plan records its hand so that it can be validated and viewed from any folder: a hand given as
// a relative path is written as the description's absolute path, with `hand_files` holding the
// description and URDF paths and a SHA-256 of their contents; a plan whose hand files have changed
// since is refused with one line naming the file.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/cli_test_util.h"

namespace trigrasp::testing_cli {
namespace {

using nlohmann::json;

// SHA-256 of description bytes, one NUL, URDF bytes, by coreutils' sha256sum (an implementation
// independent of the one under test).
std::string Sha256sum(const std::string& description, const std::string& urdf) {
  const std::string cmd =
      "{ cat '" + description + "'; printf '\\0'; cat '" + urdf + "'; } | sha256sum";
  FILE* pipe = popen(cmd.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  char buf[128] = {0};
  const size_t n = fread(buf, 1, 64, pipe);
  pclose(pipe);
  return std::string(buf, n);
}

TEST(HandRecord, PlanWithARelativeHandPathIsUsableFromAnotherFolderUntilTheHandChanges) {
  ScratchDir dir("hand_record");
  const fs::path hands = fs::path(TRIGRASP_SOURCE_DIR) / "kinematics" / "hands";
  fs::create_directories(dir.path() / "my_hands");
  fs::copy(hands / "bh282.json", dir.path() / "my_hands" / "bh282.json");
  fs::copy(hands / "barrett_hand", dir.path() / "my_hands" / "barrett_hand",
           fs::copy_options::recursive);
  fs::create_directories(dir.path() / "elsewhere");

  // Planned in the scratch folder with the hand as a relative path.
  const RunResult plan = RunTrigrasp(
      dir, "plan sphere:0.04 --hand my_hands/bh282.json --max-evaluations 300 --out plan.json",
      "cd " + dir.path().string() + " &&");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const json j = json::parse(ReadAll(dir / "plan.json"));
  const std::string description = fs::canonical(dir.path() / "my_hands" / "bh282.json").string();
  const std::string urdf =
      fs::canonical(dir.path() / "my_hands" / "barrett_hand" / "bh282.urdf").string();
  EXPECT_EQ(j.at("hand"), description);
  EXPECT_EQ(j.at("hand_files").at("description"), description);
  EXPECT_EQ(j.at("hand_files").at("urdf"), urdf);
  EXPECT_EQ(j.at("hand_files").at("sha256"), Sha256sum(description, urdf));

  // Viewed and validated from another folder.
  const std::string elsewhere = "cd " + (dir.path() / "elsewhere").string() + " &&";
  const RunResult view = RunTrigrasp(dir, "view ../plan.json --out page.html --quiet", elsewhere);
  EXPECT_EQ(view.exit_code, 0) << view.err;
  EXPECT_TRUE(fs::exists(dir.path() / "elsewhere" / "page.html"));
  const RunResult validate = RunTrigrasp(dir, "validate ../plan.json --quiet", elsewhere);
  const bool without_mujoco = validate.err.find("without MuJoCo") != std::string::npos;
  if (!without_mujoco) {
    EXPECT_TRUE(validate.exit_code == 0 || validate.exit_code == 1) << validate.err;
  }

  // The URDF edited since: both refuse the plan, naming the description and what changed.
  WriteAll(urdf, ReadAll(urdf) + "<!-- edited -->\n");
  for (const char* command : {"view ../plan.json --out page2.html", "validate ../plan.json"}) {
    SCOPED_TRACE(command);
    const RunResult r = RunTrigrasp(dir, command, elsewhere);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    if (std::string(command).rfind("validate", 0) == 0 && without_mujoco) continue;
    EXPECT_NE(r.err.find("changed since the plan was made"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(description), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir.path() / "elsewhere" / "page2.html"));
}

// A bundled hand keeps its name (it is found wherever trigrasp runs) and records its files too.
TEST(HandRecord, BundledHandKeepsItsName) {
  ScratchDir dir("hand_record_bundled");
  const RunResult plan =
      RunTrigrasp(dir, "plan box:0.05,0.05,0.12 --planner random --max-evaluations 100");
  ASSERT_TRUE(plan.exit_code == 0 || plan.exit_code == 1) << plan.err;
  const json j = json::parse(plan.out);
  EXPECT_EQ(j.at("hand"), "barrett8");
  const std::string description = j.at("hand_files").at("description");
  EXPECT_EQ(fs::path(description).filename(), "barrett8.json");
  EXPECT_TRUE(fs::path(description).is_absolute());
  EXPECT_EQ(j.at("hand_files").at("sha256"), Sha256sum(description, j.at("hand_files").at("urdf")));
}

}  // namespace
}  // namespace trigrasp::testing_cli

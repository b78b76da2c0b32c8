// `--out FILE` (cli::WriteOutput): written atomically (json::WriteFileAtomically: temporary file
// in the same folder, fsync, rename), so a failed run leaves no partial or temporary file and does
// not touch an existing file; a successful run leaves exactly the complete document.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/cli_test_util.h"

namespace trigrasp::testing_cli {
namespace {

using nlohmann::json;

// Three contacts at 0, 120 and 240 degrees on the equator of a 3 cm sphere, normals inward:
// force closure with mu = 0.5 (the quality tests derive this case).
constexpr const char* kGoodGrasp = R"({"contacts": [
  {"point": [0.03, 0, 0], "normal": [-1, 0, 0]},
  {"point": [-0.015, 0.0259807621135, 0], "normal": [0.5, -0.866025403784, 0]},
  {"point": [-0.015, -0.0259807621135, 0], "normal": [0.5, 0.866025403784, 0]}]})";
// A normal of length 2: the contract says only normals within 1e-6 of unit length are accepted.
constexpr const char* kBadGrasp = R"({"contacts": [
  {"point": [0.03, 0, 0], "normal": [-2, 0, 0]},
  {"point": [-0.015, 0.0259807621135, 0], "normal": [0.5, -0.866025403784, 0]},
  {"point": [-0.015, -0.0259807621135, 0], "normal": [0.5, 0.866025403784, 0]}]})";

TEST(OutputFiles, FailedRunCreatesNoFile) {
  ScratchDir dir("out_fail");
  WriteAll(dir / "bad.json", kBadGrasp);
  const RunResult r =
      RunTrigrasp(dir, "quality " + (dir / "bad.json") + " --out " + (dir / "q.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  // Nothing but the input: no q.json, no q.json.tmp.<pid>.
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"bad.json"});
}

TEST(OutputFiles, FailedRunLeavesAnExistingFileUntouched) {
  ScratchDir dir("out_keep");
  WriteAll(dir / "bad.json", kBadGrasp);
  WriteAll(dir / "q.json", "previous result\n");
  const RunResult r =
      RunTrigrasp(dir, "quality " + (dir / "bad.json") + " --out " + (dir / "q.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(ReadAll(dir / "q.json"), "previous result\n");
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"bad.json", "q.json"}));
}

TEST(OutputFiles, SuccessfulRunReplacesTheFileWithTheWholeDocument) {
  ScratchDir dir("out_ok");
  WriteAll(dir / "good.json", kGoodGrasp);
  WriteAll(dir / "q.json", "previous result that is longer than nothing\n");
  const RunResult r =
      RunTrigrasp(dir, "quality " + (dir / "good.json") + " --out " + (dir / "q.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());  // the JSON went to the file, not stdout
  const json q = json::parse(ReadAll(dir / "q.json"));
  EXPECT_TRUE(q.at("force_closure").get<bool>());
  // Same bytes as the stdout form of the same run.
  const RunResult s = RunTrigrasp(dir, "quality " + (dir / "good.json"));
  ASSERT_EQ(s.exit_code, 0);
  EXPECT_EQ(ReadAll(dir / "q.json"), s.out);
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"good.json", "q.json"}));
}

TEST(OutputFiles, UnwritableTargetIsExit2NamingThePath) {
  ScratchDir dir("out_unwritable");
  WriteAll(dir / "good.json", kGoodGrasp);
  const std::string target = dir / "no_such_folder/q.json";
  const RunResult r = RunTrigrasp(dir, "quality " + (dir / "good.json") + " --out " + target);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(CountLines(r.err), 1);
  EXPECT_NE(r.err.find(target), std::string::npos) << r.err;
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"good.json"});
}

}  // namespace
}  // namespace trigrasp::testing_cli

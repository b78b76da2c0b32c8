// Bad input to the `trigrasp` binary: every case exits 2 with exactly one line on
// stderr, nothing on stdout, and a message that names the offending spec or file (contract §4).
// Cases found by the fuzzers or by review of the fuzz findings:
// - primitive specs outside 1 um .. 1 km (box:1e308,... gave torque_scale inf; sphere:1e200 and
//   cylinder:1e-200,1e-200 gave objects whose rays miss);
// - `view` on a plan with a number JSON cannot hold (1e999: nlohmann out_of_range, not a
//   parse_error) or a field of the wrong JSON type;
// - `plan` on a flat mesh (one triangle; two coplanar ones: Qhull's message is 60 lines long).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/cli/cli_test_util.h"

namespace trigrasp::testing_cli {
namespace {

// Exit 2, one line "trigrasp: ..." on stderr containing every string of `names`, empty stdout.
void ExpectUsageError(const RunResult& r, const std::vector<std::string>& names) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("trigrasp: ", 0), 0u) << r.err;
  for (const auto& name : names) EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
}

TEST(BadInput, PrimitiveSpecsOutsideOneMicronToOneKilometreNameTheSpec) {
  ScratchDir dir("bad_specs");
  for (const std::string spec : {"box:1e308,1e308,1e308", "sphere:1e200", "cylinder:1e-200,1e-200",
                                 "sphere:1001", "box:0.1,0.1,9e-7", "cone:0.05,1e-9,0.1"}) {
    SCOPED_TRACE(spec);
    for (const std::string command : {"info", "plan"}) {
      const RunResult r = RunTrigrasp(dir, command + " " + spec);
      ExpectUsageError(r, {"primitive spec '" + spec + "'", "between 1e-06 and 1000 m"});
    }
  }
}

TEST(BadInput, PrimitiveSpecsAtTheRangeEndsAreAccepted) {
  ScratchDir dir("edge_specs");
  // The range ends themselves (and a cone tip radius of exactly 0) load with finite numbers.
  for (const std::string spec :
       {"sphere:1e-6", "sphere:1000", "box:1000,1000,1e-6", "cone:0.05,0,0.1"}) {
    SCOPED_TRACE(spec);
    const RunResult r = RunTrigrasp(dir, "info " + spec);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.at("torque_scale").is_number()) << r.out;  // inf/NaN would be null
    EXPECT_GT(j.at("torque_scale").get<double>(), 0);
  }
}

TEST(BadInput, ViewOfAPlanWithAnOverflowingNumberNamesTheFile) {
  ScratchDir dir("view_overflow");
  WriteAll(dir / "plan.json", R"({"status": "success", "grasp": {"max_penetration_m": 1e999}})");
  ExpectUsageError(RunTrigrasp(dir, "view " + (dir / "plan.json") + " --out " + (dir / "p.html")),
                   {"plan.json", "1e999"});
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"plan.json"});  // no page written
}

TEST(BadInput, ViewOfAPlanWithFieldsOfTheWrongTypeNamesTheFileAndField) {
  ScratchDir dir("view_types");
  struct Case {
    std::string json, extra_args, field;
  };
  const std::vector<Case> cases = {
      {R"({"object": 5})", "--object sphere:0.04", "\"object\""},
      {R"({"object": {"source": 5}})", "", "object.source"},
      {R"({"object": {"source": "sphere:0.04"}, "grasp": "x"})", "", "grasp"},
      // (The wrist pose is read only when a hand is drawn.)
      {R"({"object": {"source": "sphere:0.04"}, "hand": "barrett8", "grasp": {"wrist_pose": 5}})",
       "", "grasp.wrist_pose"},
      {R"({"object": {"source": "sphere:0.04"}, "hand": 5})", "", "hand"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.json);
    WriteAll(dir / "plan.json", c.json);
    const RunResult r = RunTrigrasp(
        dir, "view " + (dir / "plan.json") + " --out " + (dir / "p.html") + " " + c.extra_args);
    ExpectUsageError(r, {"plan.json", c.field});
  }
}

TEST(BadInput, PlanOnAFlatMeshNamesTheFileInOneShortLine) {
  ScratchDir dir("flat_mesh");
  WriteAll(dir / "triangle.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\n");
  WriteAll(dir / "square.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0.1 0.1 0\nf 1 2 3\nf 2 4 3\n");
  WriteAll(dir / "segment.obj", "v 0 0 0\nv 0.1 0 0\nv 0.2 0 0\nf 1 2 3\n");  // all degenerate
  for (const std::string name : {"triangle.obj", "square.obj", "segment.obj"}) {
    SCOPED_TRACE(name);
    for (const std::string command : {"plan", "fit"}) {
      const RunResult r = RunTrigrasp(dir, command + " " + (dir / name));
      ExpectUsageError(r, {"'" + (dir / name) + "'"});
      // Qhull's own report of a flat input runs over ~60 lines; only its first line is kept.
      EXPECT_LT(r.err.size(), 300u) << r.err;
    }
  }
}

}  // namespace
}  // namespace trigrasp::testing_cli

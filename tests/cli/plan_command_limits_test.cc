// Hard limits, degenerate objects and determinism of `trigrasp plan`.
//
// Every case must end with a clear answer — exit 0/1 with a contract §7 status, or exit 2 with one
// line on stderr — within its time limit (+10 %), never a hang or a crash:
// - objects far too large or too small for the hand -> status "unreachable";
// - a single flat triangle, a point cloud given as a mesh (PLY with vertices, no faces) -> exit 2
//   or "unreachable";
// - a 2-million-triangle mesh plans within this machine's memory and its size is reported;
// - --time-limit-ms and --max-evaluations bound the search;
// - the same inputs and seed give byte-identical JSON (except the wall times in stats, which
//   measure the run itself), also when the process is pinned to one CPU.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "tests/cli/cli_test_util.h"

namespace trigrasp::testing_cli {
namespace {

using nlohmann::json;

// Process start-up + object/hand loading is outside the planner's clock: allowance for it when
// the wall time of the whole process is compared with the time limit (measured here: the bundled
// YCB objects and barrett8 load in well under 1 s on one core). Under ASan/TSan loading is
// several times slower (3.1 s measured for the mustard bottle on the loaded machine): 3x.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr double kStartupAllowanceS = 9.0;
#else
constexpr double kStartupAllowanceS = 3.0;
#endif

json ParsePlan(const RunResult& r) {
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.exit_code << ": " << r.err;
  json j = json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  EXPECT_TRUE(j.is_object()) << r.out;
  return j;
}

// Exit 0 <=> status success (contract §4: 1 = ran correctly but no acceptable grasp).
void ExpectExitMatchesStatus(const RunResult& r, const json& j) {
  const std::string status = j.value("status", "");
  EXPECT_EQ(r.exit_code == 0, status == "success") << status << " exit " << r.exit_code;
  if (status != "success") {
    EXPECT_TRUE(j.at("grasp").is_null());
  }
}

// Exit 2 with one line on stderr and nothing on stdout, or a plan JSON saying "unreachable".
void ExpectErrorOrUnreachable(const RunResult& r) {
  if (r.exit_code == 2) {
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    return;
  }
  const json j = ParsePlan(r);
  EXPECT_EQ(j.value("status", ""), "unreachable") << r.out;
  EXPECT_EQ(r.exit_code, 1);
}

TEST(PlanLimits, ObjectFarTooLargeForTheHandIsUnreachable) {
  ScratchDir dir("plan_large");
  // A 2 m ball: the Barrett hand spans about 0.3 m fully open.
  const RunResult r = RunTrigrasp(dir, "plan sphere:1.0 --time-limit-ms 2000");
  const json j = ParsePlan(r);
  EXPECT_EQ(j.value("status", ""), "unreachable") << r.out;
  ExpectExitMatchesStatus(r, j);
  EXPECT_LT(r.wall_s, 1.1 * 2.0 + kStartupAllowanceS);
}

TEST(PlanLimits, ObjectFarTooSmallForTheHandIsUnreachable) {
  ScratchDir dir("plan_small");
  // A 1 mm ball: far below the fingertip pads' width (about 2 cm).
  const RunResult r = RunTrigrasp(dir, "plan sphere:0.0005 --time-limit-ms 2000");
  const json j = ParsePlan(r);
  EXPECT_EQ(j.value("status", ""), "unreachable") << r.out;
  ExpectExitMatchesStatus(r, j);
  EXPECT_LT(r.wall_s, 1.1 * 2.0 + kStartupAllowanceS);
}

TEST(PlanLimits, SingleFlatTriangleIsAnErrorOrUnreachable) {
  ScratchDir dir("plan_triangle");
  WriteAll(dir / "triangle.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\n");
  const RunResult r = RunTrigrasp(dir, "plan " + (dir / "triangle.obj") + " --time-limit-ms 2000");
  ExpectErrorOrUnreachable(r);
  if (r.exit_code == 2) {
    EXPECT_NE(r.err.find("triangle.obj"), std::string::npos) << r.err;
  }
  EXPECT_LT(r.wall_s, 1.1 * 2.0 + kStartupAllowanceS);
}

TEST(PlanLimits, PointCloudGivenAsAMeshIsAnErrorNamingTheFile) {
  ScratchDir dir("plan_cloud");
  WriteAll(dir / "cloud.ply",
           "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
           "property float z\nend_header\n0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n");
  const RunResult r = RunTrigrasp(dir, "plan " + (dir / "cloud.ply") + " --time-limit-ms 2000");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("cloud.ply"), std::string::npos) << r.err;
}

// Binary STL of a UV sphere of radius r with `lon` longitudes and `lat` latitude bands:
// 2 lon (lat - 1) triangles (one per pole segment, two per other band segment).
int64_t WriteSphereStl(const std::string& path, double r, int lon, int lat) {
  std::ofstream out(path, std::ios::binary);
  char header[80] = "trigrasp plan limits test: UV sphere";  // not "solid...": binary
  out.write(header, 80);
  const uint32_t n = static_cast<uint32_t>(2) * lon * (lat - 1);
  out.write(reinterpret_cast<const char*>(&n), 4);
  auto point = [&](int i, int k) {
    // The poles exactly (sin(pi) != 0 in floating point would give lon distinct south poles).
    if (k == 0) return std::array<float, 3>{0.f, 0.f, static_cast<float>(r)};
    if (k == lat) return std::array<float, 3>{0.f, 0.f, static_cast<float>(-r)};
    const double theta = M_PI * k / lat, phi = 2 * M_PI * (i % lon) / lon;
    return std::array<float, 3>{static_cast<float>(r * std::sin(theta) * std::cos(phi)),
                                static_cast<float>(r * std::sin(theta) * std::sin(phi)),
                                static_cast<float>(r * std::cos(theta))};
  };
  uint32_t written = 0;
  auto tri = [&](const std::array<float, 3>& a, const std::array<float, 3>& b,
                 const std::array<float, 3>& c) {
    const float normal[3] = {0, 0, 0};
    const uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(normal), 12);
    out.write(reinterpret_cast<const char*>(a.data()), 12);
    out.write(reinterpret_cast<const char*>(b.data()), 12);
    out.write(reinterpret_cast<const char*>(c.data()), 12);
    out.write(reinterpret_cast<const char*>(&attr), 2);
    ++written;
  };
  for (int k = 0; k < lat; ++k) {
    for (int i = 0; i < lon; ++i) {
      // Counter-clockwise seen from outside.
      if (k > 0) tri(point(i, k), point(i, k + 1), point(i + 1, k));
      if (k < lat - 1) tri(point(i + 1, k), point(i, k + 1), point(i + 1, k + 1));
    }
  }
  EXPECT_EQ(written, n);
  return n;
}

TEST(PlanLimits, TwoMillionTriangleMeshPlansWithinMemoryAndReportsItsSize) {
  ScratchDir dir("plan_big");
  // 2 * 1000 * 1000 = 2,000,000 triangles, a 4 cm ball (graspable), 100 MB of binary STL.
  // Under AddressSanitizer (scripts/test --sanitize, ~10x slower) a tenth of that: the sanitizer
  // looks for memory errors, which the smaller mesh exercises the same way.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  constexpr int kLon = 316;
#else
  constexpr int kLon = 1000;
#endif
  const int64_t n = WriteSphereStl(dir / "ball.stl", 0.04, kLon, kLon + 1);
  ASSERT_EQ(n, 2LL * kLon * kLon);
  // Its size, as `trigrasp info` reports it.
  const RunResult info = RunTrigrasp(dir, "info " + (dir / "ball.stl"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const json stats = json::parse(info.out);
  EXPECT_EQ(stats.at("triangles").get<int64_t>(), n);
  // Every corner of the file is shared by the neighbouring facets bit-identically: the STL
  // reader joins them into lon * (lat - 1) + 2 vertices.
  EXPECT_EQ(stats.at("vertices").get<int64_t>(), int64_t{kLon} * kLon + 2);
  // The plan, with a budget of evaluations (a time limit would also cover loading and fitting,
  // which alone take tens of seconds for this mesh): a contract §7 answer about this ball.
  const RunResult r = RunTrigrasp(dir, "plan " + (dir / "ball.stl") + " --max-evaluations 300");
  const json j = ParsePlan(r);
  ExpectExitMatchesStatus(r, j);
  const std::string status = j.value("status", "");
  EXPECT_TRUE(status == "success" || status == "no_force_closure" || status == "unreachable" ||
              status == "time_limit")
      << status;
  // The object is the 4 cm ball: its vertices lie on the sphere (float32 coordinates, error
  // ~1e-9 m) and it is symmetric about the origin, so the centre is the origin and the torque
  // scale the radius, to 1e-6 m; the fitted primitive is that sphere (1 % on the radius).
  const json& object = j.at("object");
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(object.at("center")[i].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(object.at("torque_scale").get<double>(), 0.04, 1e-6);
  EXPECT_EQ(object.at("primitive").at("primitive"), "sphere") << object.dump();
  EXPECT_NEAR(object.at("primitive").at("dimensions").at("radius").get<double>(), 0.04, 4e-4);
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  // A 4 cm ball is well within the hand's span: 300 evaluations find a grasp (the sanitizer
  // builds plan a coarser ball, whose answer the status check above admits).
  EXPECT_EQ(status, "success") << j.value("message", "");
#endif
  if (status == "success") {
    // The contacts are ray hits on the facets: within the facets' sagitta (r (2 pi / lon)^2 / 8
    // ~ 2e-7 m at 1000 longitudes) plus float32 rounding of the ball's radius; 1e-5 m bound.
    for (const json& contact : j.at("grasp").at("contacts")) {
      const json& p = contact.at("point");
      const double x = p[0].get<double>(), y = p[1].get<double>(), z = p[2].get<double>();
      EXPECT_NEAR(std::sqrt(x * x + y * y + z * z), 0.04, 1e-5) << contact.dump();
    }
  }
  // Peak memory of the planner process (the largest child so far; the earlier children are far
  // smaller). The machine has 24 GB shared by several processes: allow 4 GB.
  struct rusage usage;
  getrusage(RUSAGE_CHILDREN, &usage);
  const double peak_gb = usage.ru_maxrss / 1024.0 / 1024.0;
  RecordProperty("peak_rss_gb", std::to_string(peak_gb));
  std::printf("%lld-triangle plan: status %s, wall %.1f s, peak RSS %.2f GB\n",
              static_cast<long long>(n), j.value("status", "").c_str(), r.wall_s, peak_gb);
  EXPECT_LT(peak_gb, 4.0);
}

// The limit covers the whole query: loading and fitting count against it, so the planner gets
// what remains, and stats reports the split (time_ms = load_ms + fit_ms + plan_ms). The orange
// scan takes 0.2 s to load and fit (the ray caster and distance field included), a good part of
// 800 ms. The planner checks the clock between steps that are not interruptible (inverse
// kinematics, an acceptance check, the final quality): they took up to 64 ms with two of these
// tests at once on the 2-core machine, and up to 104 ms with four. The smaller limit is 800 ms,
// so its 10 % covers one such step at the load CTest puts on the machine.
TEST(PlanLimits, TimeLimitCoversLoadingFittingAndPlanningWithinTenPercent) {
  ScratchDir dir("plan_time");
  for (const char* name : {"017_orange", "006_mustard_bottle"}) {
    for (const int limit_ms : {800, 1600}) {
      SCOPED_TRACE(std::string(name) + " " + std::to_string(limit_ms));
      // No evaluation budget, so the clock is what stops the search.
      const RunResult r = RunTrigrasp(dir, std::string("plan ") + name + " --time-limit-ms " +
                                               std::to_string(limit_ms) + " --seed 5");
      const json j = ParsePlan(r);
      ExpectExitMatchesStatus(r, j);
      const json& stats = j.at("stats");
      const double load_ms = stats.at("load_ms"), fit_ms = stats.at("fit_ms");
      const double plan_ms = stats.at("plan_ms"), time_ms = stats.at("time_ms");
      EXPECT_GT(load_ms, 0);
      EXPECT_GT(fit_ms, 0);  // a scan, not an analytic primitive: fitting takes time
      EXPECT_NEAR(time_ms, load_ms + fit_ms + plan_ms, 1e-9 * time_ms);
      // The planner's share ends within 10 % of the limit after what loading and fitting left
      // (under a sanitizer loading alone may exceed the limit: the planner then stops at once).
      const double left_ms = std::max(0.0, limit_ms - load_ms - fit_ms);
      EXPECT_LE(plan_ms, left_ms + 0.1 * limit_ms) << r.out;
      if (left_ms > 0) {
        EXPECT_LE(time_ms, 1.1 * limit_ms) << r.out;
      }
      EXPECT_LT(r.wall_s, std::max(1.1 * limit_ms, time_ms) / 1000.0 + kStartupAllowanceS);
    }
  }
}

TEST(PlanLimits, EvaluationLimitIsHonoured) {
  ScratchDir dir("plan_evals");
  for (const char* planner : {"optimize", "random"}) {
    SCOPED_TRACE(planner);
    const RunResult r =
        RunTrigrasp(dir, std::string("plan cylinder:0.03,0.12 --planner ") + planner +
                             " --max-evaluations 50 --time-limit-ms 20000");
    const json j = ParsePlan(r);
    ExpectExitMatchesStatus(r, j);
    const long evaluations = j.at("stats").at("quality_evaluations").get<long>();
    EXPECT_GT(evaluations, 0);
    EXPECT_LE(evaluations, 50);
  }
}

// The plan document without the fields that measure the run itself (the wall times in stats).
std::string WithoutTimeMs(const std::string& text) {
  static const std::regex wall_times("\"(time|load|fit|plan)_ms\": [^,\\n}]*");
  return std::regex_replace(text, wall_times, "\"$1_ms\": 0");
}

TEST(PlanDeterminism, SameInputsAndSeedGiveIdenticalJson) {
  ScratchDir dir("plan_determinism");
  const std::string object =
      std::string(TRIGRASP_SOURCE_DIR) + "/meshes/data/ycb/" + "006_mustard_bottle.obj";
  for (const char* planner : {"optimize", "random"}) {
    SCOPED_TRACE(planner);
    // The evaluation budget ends the search; the time limit is far away and never binds.
    const std::string args = "plan " + object + " --planner " + planner +
                             " --seed 11 --max-evaluations 300 --time-limit-ms 120000";
    const RunResult a = RunTrigrasp(dir, args);
    const RunResult b = RunTrigrasp(dir, args);
    const RunResult one_cpu = RunTrigrasp(dir, args, "taskset -c 0");
    ASSERT_TRUE(a.exit_code == 0 || a.exit_code == 1) << a.err;
    EXPECT_EQ(a.exit_code, b.exit_code);
    EXPECT_EQ(a.exit_code, one_cpu.exit_code);
    EXPECT_EQ(WithoutTimeMs(a.out), WithoutTimeMs(b.out));
    EXPECT_EQ(WithoutTimeMs(a.out), WithoutTimeMs(one_cpu.out));
    // Another seed is another search (else the seed would not be used at all).
    const RunResult other =
        RunTrigrasp(dir, "plan " + object + " --planner " + planner +
                             " --seed 12 --max-evaluations 300 --time-limit-ms 120000");
    EXPECT_NE(WithoutTimeMs(a.out), WithoutTimeMs(other.out));
  }
}

}  // namespace
}  // namespace trigrasp::testing_cli

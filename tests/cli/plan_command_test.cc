// `trigrasp plan ... --planner random` through the built binary: contract §7 fields, the
// reported quality equal to `trigrasp quality` on the same contacts, determinism per seed, the
// exit codes 0 / 1 / 2.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

const std::string kTrigrasp = std::string(TRIGRASP_BINARY_DIR) + "/cli/trigrasp";

struct CommandRun {
  int code = -1;
  std::string out;
  std::string err;
};

// Runs trigrasp with `args` (shell-quoted by the caller), capturing stdout and stderr.
CommandRun Trigrasp(const std::string& args, const std::string& tag) {
  const std::string dir = std::string(TRIGRASP_BINARY_DIR) + "/tests/taxonomy";
  const std::string out = dir + "/plan_" + tag + ".out", err = dir + "/plan_" + tag + ".err";
  const std::string cmd = kTrigrasp + " " + args + " > " + out + " 2> " + err;
  CommandRun r;
  const int status = std::system(cmd.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

nlohmann::json WithoutTime(nlohmann::json j) {
  // Wall times are the only fields that may differ between runs.
  for (const char* ms : {"time_ms", "load_ms", "fit_ms", "plan_ms"}) j["stats"].erase(ms);
  return j;
}

// grasp.quality of the plan `j` equals `trigrasp quality` on its contacts with the plan's
// settings (`tag` names the scratch files).
void ExpectQualityOfItsContacts(const nlohmann::json& j, const std::string& tag) {
  const nlohmann::json& g = j["grasp"];
  nlohmann::json q = {{"contacts", nlohmann::json::array()},
                      {"friction", j["settings"]["friction"]},
                      {"cone_edges", j["settings"]["cone_edges"]},
                      {"center", j["object"]["center"]},
                      {"torque_scale", j["object"]["torque_scale"]}};
  for (const auto& c : g["contacts"]) {
    q["contacts"].push_back({{"point", c["point"]}, {"normal", c["normal"]}});
  }
  const std::string qfile =
      std::string(TRIGRASP_BINARY_DIR) + "/tests/taxonomy/plan_" + tag + "_q.json";
  std::ofstream(qfile) << q.dump();
  const CommandRun rq = Trigrasp("quality " + qfile, tag + "_quality");
  ASSERT_EQ(rq.code, 0) << rq.err;
  const nlohmann::json jq = nlohmann::json::parse(rq.out);
  for (const char* k : {"force_closure", "J", "J_normalized", "epsilon", "volume"}) {
    EXPECT_EQ(jq[k], g["quality"][k]) << k;
  }
}

TEST(PlanCommandTest, RandomPlannerContractOutput) {
  const CommandRun r = Trigrasp("plan box:0.06,0.04,0.2 --planner random --seed 3", "box");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["hand"], "barrett8");
  EXPECT_EQ(j["planner"], "random");
  EXPECT_EQ(j["object"]["source"], "box:0.06,0.04,0.2");
  EXPECT_EQ(j["object"]["primitive"]["primitive"], "box");
  // Circumradius of the box: half its diagonal.
  EXPECT_NEAR(j["object"]["torque_scale"].get<double>(),
              0.5 * std::sqrt(0.06 * 0.06 + 0.04 * 0.04 + 0.2 * 0.2), 1e-12);
  EXPECT_EQ(j["settings"]["friction"], 0.5);
  EXPECT_EQ(j["settings"]["cone_edges"], 8);
  EXPECT_EQ(j["settings"]["seed"], 3);
  const nlohmann::json& g = j["grasp"];
  const std::string type = g["type"];
  EXPECT_TRUE(type == "pinch" || type == "thumb_supported_pinch") << type;
  ASSERT_EQ(g["wrist_pose"]["position"].size(), 3u);
  ASSERT_EQ(g["wrist_pose"]["quaternion"].size(), 4u);
  double qn = 0;
  for (double v : g["wrist_pose"]["quaternion"]) qn += v * v;
  EXPECT_NEAR(qn, 1.0, 1e-12);
  // barrett8 = the BH8-282 URDF: 8 movable joints (j11 j12 j13 j21 j22 j23 j32 j33).
  EXPECT_EQ(g["joints"].size(), 8u);
  EXPECT_TRUE(g["joints"].contains("bh_j11_joint"));
  ASSERT_EQ(g["contacts"].size(), 3u);
  for (const auto& c : g["contacts"]) {
    EXPECT_TRUE(c["finger"] == "F1" || c["finger"] == "F2" || c["finger"] == "F3");
    EXPECT_FALSE(c["link"].get<std::string>().empty());
    EXPECT_EQ(c["point"].size(), 3u);
    EXPECT_EQ(c["normal"].size(), 3u);
  }
  EXPECT_TRUE(g["quality"]["force_closure"].get<bool>());
  EXPECT_LE(g["max_penetration_m"].get<double>(), 1e-3);
  EXPECT_LE(g["max_reach_error_m"].get<double>(), 1e-3);
  EXPECT_GE(g["max_self_penetration_m"].get<double>(), 0.0);
  EXPECT_LE(g["max_self_penetration_m"].get<double>(), 1e-3);
  EXPECT_GT(j["stats"]["quality_evaluations"].get<long>(), 0);
  EXPECT_GE(j["stats"]["seeds_tried"].get<int>(), 1);

  // grasp.quality equals `trigrasp quality` on the contacts with the same settings.
  ExpectQualityOfItsContacts(j, "box");
}

// A palm-supported pinch wrapping an 8 cm ball (optimiser, seed 2): the palm holds its planned
// contact and the fingers close until they touch, so each finger's inner link rests on the ball
// and reports its contact (on the ball's surface with its inward normal); the reported quality is
// `trigrasp quality` on every contact.
TEST(PlanCommandTest, InnerLinksRestingOnTheObjectReportTheirContacts) {
  const CommandRun r =
      Trigrasp("plan sphere:0.08 --grasp-type palm_supported_pinch --seed 2 --quiet", "wrap");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& g = j["grasp"];
  int touching = 0;
  for (const auto& c : g["contacts"]) {
    const std::string link = c["link"].get<std::string>();
    if (link != "bh_finger_12_link" && link != "bh_finger_22_link" && link != "bh_finger_32_link") {
      continue;  // the palm and the fingertips
    }
    ++touching;
    // On the ball (radius 0.08 about the origin) within the surface tolerance, normal inward.
    double r2 = 0, dot = 0;
    for (int k = 0; k < 3; ++k) {
      r2 += std::pow(c["point"][k].get<double>(), 2);
      dot += c["point"][k].get<double>() * c["normal"][k].get<double>();
    }
    EXPECT_NEAR(std::sqrt(r2), 0.08, 5e-4) << link;
    EXPECT_NEAR(dot / std::sqrt(r2), -1.0, 1e-3) << link;  // the sphere's normal is radial
  }
  EXPECT_EQ(touching, 3);
  ExpectQualityOfItsContacts(j, "wrap");
}

TEST(PlanCommandTest, SameSeedSameJsonDifferentSeedDiffers) {
  const CommandRun a = Trigrasp("plan cylinder:0.03,0.12 --planner random --seed 11", "a");
  const CommandRun b = Trigrasp("plan cylinder:0.03,0.12 --planner random --seed 11", "b");
  const CommandRun c = Trigrasp("plan cylinder:0.03,0.12 --planner random --seed 12", "c");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out),
                       jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(WithoutTime(ja).dump(), WithoutTime(jb).dump());
  EXPECT_NE(ja["grasp"]["preform"].dump(), jc["grasp"]["preform"].dump());
}

TEST(PlanCommandTest, OutFileAndNoGraspExitOne) {
  const std::string path = std::string(TRIGRASP_BINARY_DIR) + "/tests/taxonomy/plan_out.json";
  std::remove(path.c_str());
  // Friction 0: three or four contacts with normal forces only span at most 4 of the 6 wrench
  // dimensions, so no grasp is force closure: exit 1, the JSON still written and saying why.
  const CommandRun r = Trigrasp(
      "plan sphere:0.035 --planner random --friction 0 --max-evaluations 40 --out " + path, "nofc");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(r.out.empty());
  std::ifstream in(path);
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "no_force_closure");
  EXPECT_TRUE(j["grasp"].is_null());
  EXPECT_FALSE(j["message"].get<std::string>().empty());
  EXPECT_EQ(j["stats"]["quality_evaluations"], 40);
}

TEST(PlanCommandTest, BadInputExitsTwoWithOneLine) {
  const struct {
    const char* args;
    const char* expect;
  } cases[] = {
      {"plan box:0.06,0.04,0.2 --planner random --friction -1", "--friction"},
      {"plan box:0.06,0.04,0.2 --planner random --cone-edges 2", "--cone-edges"},
      {"plan box:0.06,0.04,0.2 --planner random --grasp-type grab", "grab"},
      {"plan box:0.06,0.04,0.2 --planner random --grasp-type spherical", "Table 2"},
      {"plan box:0.06,0.04,0.2 --planner magic", "--planner"},
      {"plan box:0.06,0.04,0.2 --planner random --time-limit-ms -3", "--time-limit-ms"},
      {"plan box:0.06,0.04,0.2 --planner random --trials 0", "trials_per_type"},
      {"plan no_such_file.obj --planner random", "no_such_file.obj"},
      {"plan box:0.06,0.04,0.2 --planner random --hand nohand", "nohand"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const CommandRun r = Trigrasp(c.args, "bad" + std::to_string(i++));
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace

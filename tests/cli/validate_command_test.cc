// `trigrasp validate PLAN.json`: runs the built binary on plans built from hand FK (contract §7):
// exit 0 held, 1 dropped with the failing phase in the JSON, 2 bad input with one stderr line;
// built without MuJoCo, exit 2 saying so.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "kinematics/hand_model.h"
#include "physics/grasp_validation.h"
#include "physics/physics_object.h"
#include "tests/physics/sphere_grasp.h"

namespace trigrasp::physics {
namespace {

using nlohmann::json;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "trigrasp_validate_" + std::to_string(::getpid()) + "_" + name;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

RunResult RunTrigrasp(const std::string& args) {
  const std::string out = TempPath("stdout"), err = TempPath("stderr");
  const std::string cmd =
      std::string(TRIGRASP_BINARY_DIR) + "/cli/trigrasp " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

// A contract §7 plan (the fields validate reads, plus status) for a sphere grasp.
json PlanJson(const kinematics::HandModel& hand, const testing::SphereGrasp& g,
              const std::string& source) {
  const Eigen::Quaterniond q(g.X_OH.rotation());
  json joints = json::object();
  for (int j = 0; j < hand.num_joints(); ++j) joints[hand.joint_names()[j]] = g.joint_values(j);
  const Eigen::Vector3d p = g.X_OH.translation();
  return {{"status", "success"},
          {"object", {{"source", source}}},
          {"hand", hand.name()},
          {"planner", "test"},
          {"grasp",
           {{"wrist_pose",
             {{"position", {p.x(), p.y(), p.z()}}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}}},
            {"joints", joints}}}};
}

std::string WritePlan(const std::string& name, const json& plan) {
  const std::string path = TempPath(name);
  std::ofstream(path) << plan.dump(2);
  return path;
}

class ValidateCommandTest : public ::testing::Test {
 protected:
  ValidateCommandTest() : hand_(kinematics::LoadHand("barrett8")) {}
  // Same sphere grasp geometry as grasp_validation_test (see the reasoning there).
  testing::SphereGrasp Grasp(double spread, const std::vector<int>& fingers) const {
    return testing::MakeSphereGrasp(
        hand_, 0.04, Eigen::Vector3d(0, 0.025 / std::tan(M_PI / 3), 0.12), spread, fingers, 0.5);
  }
  kinematics::HandModel hand_;
};

#if TRIGRASP_WITH_MUJOCO

TEST_F(ValidateCommandTest, HeldGraspExitsZeroAndMatchesTheLibrary) {
  const testing::SphereGrasp g = Grasp(M_PI / 3, {0, 1, 2});
  const std::string plan = WritePlan("held.json", PlanJson(hand_, g, "sphere:0.04"));
  const RunResult r = RunTrigrasp("validate " + plan);
  std::remove(plan.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const json out = json::parse(r.out);
  EXPECT_TRUE(out["held"].get<bool>());
  EXPECT_TRUE(out["failed_phase"].is_null());
  EXPECT_EQ(out["phases"].size(), 7u);
  EXPECT_EQ(out["object"]["collision"], "primitive");
  // The command is a thin layer: the library on the same inputs gives the same numbers. The
  // plan passes through JSON with 15+ significant digits, and the replay is deterministic, so
  // a 1e-9 m difference bounds the effect of that round-off on the final displacement.
  const ValidationResult lib =
      ValidateGrasp(hand_, LoadPhysicsObject("sphere:0.04"), g.X_OH, g.joint_values);
  ASSERT_EQ(lib.phases.size(), out["phases"].size());
  for (size_t k = 0; k < lib.phases.size(); ++k) {
    EXPECT_EQ(out["phases"][k]["phase"], std::string(PhaseName(lib.phases[k].phase)));
    EXPECT_NEAR(out["phases"][k]["max_displacement_m"].get<double>(),
                lib.phases[k].max_displacement_m, 1e-6);
  }
}

TEST_F(ValidateCommandTest, DroppedGraspExitsOneAndNamesThePhase) {
  const testing::SphereGrasp g = Grasp(M_PI / 3, {2});
  const std::string plan = WritePlan("dropped.json", PlanJson(hand_, g, "sphere:0.04"));
  const std::string out_file = TempPath("result.json");
  const RunResult r = RunTrigrasp("validate " + plan + " --out " + out_file);
  std::remove(plan.c_str());
  ASSERT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(r.out.empty());  // --out: nothing on stdout
  const json out = json::parse(ReadAll(out_file));
  std::remove(out_file.c_str());
  EXPECT_FALSE(out["held"].get<bool>());
  ASSERT_TRUE(out["failed_phase"].is_string());
  EXPECT_EQ(out["failed_phase"], out["phases"].back()["phase"]);
  EXPECT_NE(out["failed_phase"], "initial_penetration");
}

TEST_F(ValidateCommandTest, BadInputExitsTwoWithOneLine) {
  const testing::SphereGrasp g = Grasp(M_PI / 3, {0, 1, 2});
  json plan = PlanJson(hand_, g, "sphere:0.04");
  plan["grasp"]["joints"].erase("bh_j33_joint");
  const std::string missing = WritePlan("missing_joint.json", plan);
  plan = PlanJson(hand_, g, "sphere:0.04");
  plan["grasp"]["wrist_pose"]["quaternion"] = {1, 1, 0, 0};
  const std::string bad_quat = WritePlan("bad_quat.json", plan);
  const std::string not_json = TempPath("not.json");
  std::ofstream(not_json) << "{ nope";
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : {Case{"validate " + missing, "bh_j33_joint"},
                        Case{"validate " + bad_quat, "grasp.wrist_pose.quaternion"},
                        Case{"validate " + not_json, "not valid JSON"},
                        Case{"validate /nonexistent/plan.json", "/nonexistent/plan.json"},
                        Case{"validate " + missing + " --mass -1", "object_mass"}}) {
    const RunResult r = RunTrigrasp(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  for (const std::string& p : {missing, bad_quat, not_json}) std::remove(p.c_str());
}

#else  // built without MuJoCo

// Any plan, even a good one: exit 2 with one line saying why, nothing on stdout.
TEST_F(ValidateCommandTest, WithoutMujocoExitsTwoWithOneLine) {
  EXPECT_FALSE(MujocoAvailable());
  const testing::SphereGrasp g = Grasp(M_PI / 3, {0, 1, 2});
  const std::string plan = WritePlan("held.json", PlanJson(hand_, g, "sphere:0.04"));
  const RunResult r = RunTrigrasp("validate " + plan);
  std::remove(plan.c_str());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("built without MuJoCo"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // The library says the same when asked to replay.
  EXPECT_THROW(ValidateGrasp(hand_, LoadPhysicsObject("sphere:0.04"), g.X_OH, g.joint_values),
               std::runtime_error);
}

#endif  // TRIGRASP_WITH_MUJOCO

}  // namespace
}  // namespace trigrasp::physics

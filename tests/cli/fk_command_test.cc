// `trigrasp fk` (contract §4) checked against forward kinematics written out by hand from the
// URDF's joint origins and axes, and its error handling (exit 2, one line, nothing on stdout).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "kinematics/hand_model.h"

namespace trigrasp::kinematics {
namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun Trigrasp(const std::string& args) {
  const std::string err_path = std::string(TRIGRASP_BINARY_DIR) + "/kinematics_fk_test.err";
  const std::string cmd =
      std::string(TRIGRASP_BINARY_DIR) + "/cli/trigrasp " + args + " 2>" + err_path;
  FILE* pipe = popen(cmd.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = pclose(pipe);
  std::ifstream in(err_path);
  std::stringstream err;
  err << in.rdbuf();
  return {WEXITSTATUS(status), out, err.str()};
}

Eigen::Vector3d V(const nlohmann::json& j) {
  return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}
Eigen::Matrix3d R(const nlohmann::json& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
}
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }
Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }

// The CLI prints 17 significant digits (nlohmann), so 1e-12 bounds only the double arithmetic
// of a ~10-term chain.
constexpr double kTol = 1e-12;

// bh282, F1 distal joint given alone: bh_j13 = 0.5 implies the master bh_j12 = 0.5 /
// 0.3442622950819672 (URDF mimic). Chain from bh282.urdf (see forward_kinematics_test.cc for the q
// = 0 numbers):
//   R_HP = Rz(1.5708) Rx(1.5708) Rz(-th12), p_HP = (-0.025, 0, 0.0252) + Rz(1.5708)(-0.05, 0,
//   0.0339) R_HD = R_HP Rz(-0.5),                    p_HD = p_HP + R_HP (-0.069936, 0.003, 0)
// Pads: p_H = R_HD p_L + p_HD with the pad's link-frame point from the hand model.
TEST(FkCommand, MatchesHandComputedChainBh282) {
  const CliRun r = Trigrasp("fk --hand bh282 --joints '{\"bh_j13_joint\": 0.5}'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double th12 = 0.5 / 0.3442622950819672;
  EXPECT_NEAR(j["joints"]["bh_j12_joint"].get<double>(), th12, 1e-15);
  EXPECT_NEAR(j["joints"]["bh_j13_joint"].get<double>(), 0.5, 1e-15);
  EXPECT_EQ(j["joints"].size(), 8u);  // every movable joint, mimic ones too
  EXPECT_EQ(j["root_link"], "bh_base_link");
  const Eigen::Matrix3d R_HP = Rz(1.5708) * Rx(1.5708) * Rz(-th12);
  const Eigen::Vector3d p_HP =
      Eigen::Vector3d(-0.025, 0, 0.0252) + Rz(1.5708) * Eigen::Vector3d(-0.05, 0, 0.0339);
  const Eigen::Matrix3d R_HD = R_HP * Rz(-0.5);
  const Eigen::Vector3d p_HD = p_HP + R_HP * Eigen::Vector3d(-0.069936, 0.003, 0);
  const auto& dist = j["links"]["bh_finger_13_link"];
  EXPECT_LT((V(dist["position"]) - p_HD).norm(), kTol);
  EXPECT_LT((R(dist["quaternion"]) - R_HD).norm(), 1e-12);
  EXPECT_NEAR(Eigen::Vector4d(dist["quaternion"][0], dist["quaternion"][1], dist["quaternion"][2],
                              dist["quaternion"][3])
                  .norm(),
              1.0, 1e-15);
  const HandModel m = LoadHand("bh282");
  const Pad& tip = m.pad(PadId::kF1Tip);
  ASSERT_EQ(tip.link_name, "bh_finger_13_link");
  EXPECT_LT((V(j["pads"]["F1_tip"]["position"]) - (R_HD * tip.p_LP + p_HD)).norm(), kTol);
  EXPECT_LT((V(j["pads"]["F1_tip"]["normal"]) - R_HD * tip.nhat_LP).norm(), kTol);
  EXPECT_EQ(j["pads"]["F1_tip"]["finger"], "F1");
  // The F2 chain is untouched (q = 0): its distal origin mirrors F1's at x = +0.025.
  EXPECT_LT((V(j["links"]["bh_finger_23_link"]["position"]) -
             Eigen::Vector3d(0.025, -0.05 - 0.069936, 0.0591 + 0.003))
                .norm(),
            1e-5);  // 1.5708 vs pi/2 in the URDF rotates the 0.07 m link by < 1e-6 m
  // Palm pad is in the root frame itself.
  EXPECT_LT((V(j["pads"]["palm"]["position"]) - m.pad(PadId::kPalm).p_LP).norm(), kTol);
}

// barrett8 (independent joints): F2 spread s about +z, then proximal th: the knuckle frame is
// R_HK = Rz(1.5708 + s) at (0.025, 0, 0.0252); the proximal frame R_HP = R_HK Rx(1.5708) Rz(-th)
// at p_HK + R_HK (-0.05, 0, 0.0339).
TEST(FkCommand, MatchesHandComputedChainBarrett8) {
  const double s = 0.7, th = 1.1;
  const CliRun r =
      Trigrasp("fk --hand barrett8 --joints '{\"bh_j21_joint\": 0.7, \"bh_j22_joint\": 1.1}'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const Eigen::Matrix3d R_HK = Rz(1.5708 + s);
  const Eigen::Vector3d p_HK(0.025, 0, 0.0252);
  const Eigen::Matrix3d R_HP = R_HK * Rx(1.5708) * Rz(-th);
  const Eigen::Vector3d p_HP = p_HK + R_HK * Eigen::Vector3d(-0.05, 0, 0.0339);
  EXPECT_LT((V(j["links"]["bh_finger_21_link"]["position"]) - p_HK).norm(), kTol);
  EXPECT_LT((R(j["links"]["bh_finger_21_link"]["quaternion"]) - R_HK).norm(), 1e-12);
  EXPECT_LT((V(j["links"]["bh_finger_22_link"]["position"]) - p_HP).norm(), kTol);
  EXPECT_LT((R(j["links"]["bh_finger_22_link"]["quaternion"]) - R_HP).norm(), 1e-12);
  // F1 is not moved by F2's spread in barrett8 (no mimic).
  EXPECT_NEAR(j["joints"]["bh_j11_joint"].get<double>(), 0.0, 0);
}

TEST(FkCommand, BadJointsExitTwoWithOneLine) {
  for (const std::string& joints :
       {std::string("'{\"nope\": 1}'"), std::string("'{\"bh_j12_joint\": \"x\"}'"),
        std::string("'{\"bh_j12_joint\": 2.5}'"), std::string("'{\"bh_j12_joint\": true}'"),
        std::string("'[1, 2]'"), std::string("'{\"bh_j13_joint\": 0.5, \"bh_j12_joint\": 0.1}'")}) {
    const CliRun r = Trigrasp("fk --hand bh282 --joints " + joints);
    EXPECT_EQ(r.code, 2) << joints;
    EXPECT_TRUE(r.out.empty()) << joints;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const CliRun unknown = Trigrasp("fk --hand bh282 --joints '{\"nope\": 1}'");
  EXPECT_NE(unknown.err.find("nope"), std::string::npos);
  const CliRun limit = Trigrasp("fk --hand bh282 --joints '{\"bh_j12_joint\": 2.5}'");
  EXPECT_NE(limit.err.find("bh_j12_joint"), std::string::npos);
  const CliRun hand = Trigrasp("fk --hand no_such_hand");
  EXPECT_EQ(hand.code, 2);
  EXPECT_NE(hand.err.find("no_such_hand"), std::string::npos);
}

}  // namespace
}  // namespace trigrasp::kinematics

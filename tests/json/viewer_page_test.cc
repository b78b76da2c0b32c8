// The viewer page writer (json/viewer_page.h): scene JSON contents checked against independent
// computations (contract §2 cone edges, FK rebuilt here from the model's joint data, meshes
// decoded from base64), and the HTML assembly. The page in a browser: viewer_page_test.py.

#include "json/viewer_page.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"

namespace trigrasp::json {
namespace {

using nlohmann::json;

std::vector<unsigned char> DecodeBase64(const std::string& s) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    int v = value(c);
    if (v < 0) continue;  // '=' padding
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 255));
    }
  }
  return out;
}

template <typename T>
std::vector<T> Decode(const std::string& s) {
  std::vector<unsigned char> bytes = DecodeBase64(s);
  EXPECT_EQ(bytes.size() % 4, 0u);
  std::vector<T> out(bytes.size() / 4);
  for (size_t i = 0; i < out.size(); ++i) {
    uint32_t bits = 0;
    for (int k = 0; k < 4; ++k) bits |= uint32_t{bytes[4 * i + k]} << (8 * k);
    std::memcpy(&out[i], &bits, 4);
  }
  return out;
}

Eigen::Isometry3d Pose(const json& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << p["position"][0], p["position"][1], p["position"][2];
  Eigen::Quaterniond q(p["quaternion"][0], p["quaternion"][1], p["quaternion"][2],
                       p["quaternion"][3]);
  X.linear() = q.toRotationMatrix();
  return X;
}

json PoseJson(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.rotation());
  return {{"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

// Link poses in the hand frame rebuilt from the model's joint data: X_HL = X_HP X_PJ Motion(q).
std::vector<Eigen::Isometry3d> ReferenceLinkPoses(const kinematics::HandModel& hand,
                                                  const Eigen::VectorXd& joint_values) {
  std::vector<Eigen::Isometry3d> X(hand.num_links());
  for (int i = 0; i < hand.num_links(); ++i) {
    const kinematics::Link& link = hand.link(i);
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    double v = link.joint >= 0 ? joint_values[link.joint] : 0.0;
    if (link.joint_type == kinematics::JointType::kRevolute) {
      motion.linear() = Eigen::AngleAxisd(v, link.axis_J).toRotationMatrix();
    } else if (link.joint_type == kinematics::JointType::kPrismatic) {
      motion.translation() = v * link.axis_J;
    }
    X[i] = link.parent < 0 ? Eigen::Isometry3d::Identity() : X[link.parent] * link.X_PJ * motion;
  }
  return X;
}

json BoxPlan() {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.translation() << -0.1, 0.01, 0.02;
  X_OH.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                  Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return {{"status", "success"},
          {"object", {{"source", "box:0.06,0.05,0.16"}}},
          {"hand", "bh282"},
          {"settings", {{"friction", 0.4}, {"cone_edges", 6}}},
          {"grasp",
           {{"type", "pinch"},
            {"wrist_pose", PoseJson(X_OH)},
            {"joints",
             {{"bh_j11_joint", 0.2},
              {"bh_j21_joint", 0.2},
              {"bh_j12_joint", 1.0},
              {"bh_j13_joint", 0.3442622950819672},
              {"bh_j32_joint", 0.5},
              {"bh_j33_joint", 0.5 * 0.3442622950819672}}},
            {"contacts",
             {{{"finger", "F1"},
               {"link", "bh_finger_13_link"},
               {"point", {0.0, 0.025, 0.0}},
               {"normal", {0.0, -1.0, 0.0}}},
              {{"finger", "F3"},
               {"link", "bh_finger_33_link"},
               {"point", {0.01, -0.025, 0.03}},
               {"normal", {0.0, 0.6, 0.8}}}}},
            {"quality", {{"force_closure", false}, {"J", -0.5}, {"epsilon", 0.0}}}}}};
}

class ViewerPageWriter : public ::testing::Test {
 protected:
  ViewerPageWriter()
      : object_(meshes::LoadObject("box:0.06,0.05,0.16")), hand_(kinematics::LoadHand("bh282")) {}
  meshes::ObjectModel object_;
  kinematics::HandModel hand_;
};

TEST_F(ViewerPageWriter, ObjectMeshRoundTripsAsFloat32) {
  json scene = GraspSceneJson(BoxPlan(), object_, &hand_);
  const meshes::TriangleMesh& mesh = object_.mesh();
  std::vector<float> p = Decode<float>(scene["object"]["mesh"]["positions"]);
  std::vector<uint32_t> t = Decode<uint32_t>(scene["object"]["mesh"]["indices"]);
  ASSERT_EQ(p.size(), 3u * mesh.num_vertices());
  ASSERT_EQ(t.size(), 3u * mesh.num_triangles());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    for (int k = 0; k < 3; ++k) {
      // Exactly the float nearest to each coordinate: the page draws float32.
      EXPECT_EQ(p[3 * v + k], static_cast<float>(mesh.vertices(k, v)));
    }
  }
  for (int i = 0; i < mesh.num_triangles(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(t[3 * i + k], uint32_t(mesh.triangles(k, i)));
  }
}

TEST_F(ViewerPageWriter, ConeEdgesFollowTheContract) {
  json scene = GraspSceneJson(BoxPlan(), object_, &hand_);
  ASSERT_EQ(scene["contacts"].size(), 2u);
  const double mu = 0.4;
  const int m = 6;
  for (const json& c : scene["contacts"]) {
    Eigen::Vector3d n(c["normal"][0], c["normal"][1], c["normal"][2]);
    // Contract §2 tangent basis: e_k = axis of smallest |n_k| (lowest k on ties).
    int k = 0;
    for (int i = 1; i < 3; ++i) {
      if (std::abs(n[i]) < std::abs(n[k])) k = i;
    }
    Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::Unit(k)).normalized();
    Eigen::Vector3d t2 = n.cross(t1);
    ASSERT_EQ(c["cone_edges"].size(), size_t(m));
    for (int j = 0; j < m; ++j) {
      const json& e = c["cone_edges"][j];
      Eigen::Vector3d f(e[0], e[1], e[2]);
      Eigen::Vector3d expected =
          n + mu * (std::cos(2 * M_PI * j / m) * t1 + std::sin(2 * M_PI * j / m) * t2);
      // Same formula evaluated in another order: a few ulps of 1.
      EXPECT_LT((f - expected).norm(), 1e-12) << "edge " << j;
    }
  }
  EXPECT_DOUBLE_EQ(scene["friction"].get<double>(), mu);
  EXPECT_EQ(scene["cone_edges"].get<int>(), m);
}

TEST_F(ViewerPageWriter, LinkPosesAreWristTimesForwardKinematics) {
  json plan = BoxPlan();
  json scene = GraspSceneJson(plan, object_, &hand_);
  Eigen::Isometry3d X_OH = Pose(plan["grasp"]["wrist_pose"]);
  Eigen::VectorXd values = Eigen::VectorXd::Zero(hand_.num_joints());
  for (auto it = plan["grasp"]["joints"].begin(); it != plan["grasp"]["joints"].end(); ++it) {
    values[hand_.JointIndex(it.key())] = it->get<double>();
  }
  std::vector<Eigen::Isometry3d> X_HL = ReferenceLinkPoses(hand_, values);
  int drawn = 0;
  for (const json& l : scene["hand"]["links"]) {
    int i = hand_.LinkIndex(l["name"].get<std::string>());
    ASSERT_GE(i, 0);
    Eigen::Isometry3d expected = X_OH * X_HL[i] * hand_.link(i).X_LV;
    Eigen::Isometry3d got = Pose(l["pose"]);
    // Chains of <= 4 rotations in double: 1e-12 m / rad is far above the rounding.
    EXPECT_LT((got.translation() - expected.translation()).norm(), 1e-12) << l["name"];
    EXPECT_LT((got.linear() - expected.linear()).norm(), 1e-12) << l["name"];
    EXPECT_EQ(l["in_contact"].get<bool>(),
              l["name"] == "bh_finger_13_link" || l["name"] == "bh_finger_33_link");
    ++drawn;
  }
  int with_mesh = 0;
  for (const kinematics::Link& link : hand_.links()) with_mesh += !link.visual_mesh.empty();
  EXPECT_EQ(drawn, with_mesh);
  EXPECT_GE(drawn, 10);  // palm + 3 x (knuckle, proximal, distal) in the BH-282 URDF
}

TEST_F(ViewerPageWriter, JointsThatContradictTheCouplingsAreRejected) {
  json plan = BoxPlan();
  plan["grasp"]["joints"]["bh_j13_joint"] = 0.8;  // mimic of bh_j12 (x 0.344) says 0.344
  try {
    GraspSceneJson(plan, object_, &hand_);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("grasp.joints"), std::string::npos) << e.what();
  }
  plan = BoxPlan();
  plan["grasp"]["joints"]["no_such_joint"] = 0.1;
  try {
    GraspSceneJson(plan, object_, &hand_);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_joint"), std::string::npos) << e.what();
  }
}

// A plan without a grasp still shows its hand (open: every joint at 0, approaching along -z of O,
// the lowest hull point 2 cm above the object's top, over its centre) and why it failed.
TEST_F(ViewerPageWriter, PlanWithoutGraspDrawsTheOpenHandAboveTheObjectAndTheReason) {
  const std::string why =
      "force-closure contacts were found, but no placement of the hand on "
      "them passed the acceptance check";
  json plan = {{"status", "unreachable"},
               {"message", why},
               {"object", {{"source", "box:0.06,0.05,0.16"}}},
               {"hand", "bh282"},
               {"grasp", nullptr}};
  json scene = GraspSceneJson(plan, object_, &hand_);
  EXPECT_EQ(scene["status"], "unreachable");
  EXPECT_EQ(scene["message"], why);
  EXPECT_TRUE(scene["contacts"].empty());
  EXPECT_EQ(scene["object"]["mesh"]["triangles"].get<int>(), object_.mesh().num_triangles());
  ASSERT_TRUE(scene["hand"].is_object());
  EXPECT_EQ(scene["hand"]["name"], "bh282");
  EXPECT_EQ(scene["hand"]["pose"], "open");
  // Link poses: one rigid X_OH = [Rx(pi), t] times FK at q = 0 (bh282's limits contain 0).
  const std::vector<Eigen::Isometry3d> X_HL =
      ReferenceLinkPoses(hand_, Eigen::VectorXd::Zero(hand_.num_joints()));
  const Eigen::Matrix3d R_OH = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::optional<Eigen::Vector3d> t_OH;
  double lowest = std::numeric_limits<double>::infinity();
  int drawn = 0;
  for (const json& l : scene["hand"]["links"]) {
    const int i = hand_.LinkIndex(l["name"].get<std::string>());
    ASSERT_GE(i, 0);
    const Eigen::Isometry3d X_OL = Pose(l["pose"]) * hand_.link(i).X_LV.inverse();
    EXPECT_LT((X_OL.linear() - R_OH * X_HL[i].linear()).norm(), 1e-12) << l["name"];
    const Eigen::Vector3d t = X_OL.translation() - R_OH * X_HL[i].translation();
    if (!t_OH) t_OH = t;
    EXPECT_LT((t - *t_OH).norm(), 1e-12) << l["name"];  // the same wrist for every link
    EXPECT_FALSE(l["in_contact"].get<bool>());
    const Eigen::Matrix3Xd& v = hand_.link(i).hull.vertices;
    for (Eigen::Index k = 0; k < v.cols(); ++k) lowest = std::min(lowest, (X_OL * v.col(k)).z());
    ++drawn;
  }
  EXPECT_GE(drawn, 10);
  ASSERT_TRUE(t_OH.has_value());
  EXPECT_NEAR(t_OH->x(), object_.center().x(), 1e-12);
  EXPECT_NEAR(t_OH->y(), object_.center().y(), 1e-12);
  // Every link of bh282 has visual and collision geometry, so the drawn hulls hold the lowest
  // point: 2 cm above the box's top (z = 0.08), to rounding.
  EXPECT_NEAR(lowest, 0.08 + 0.02, 1e-9);
  // Without a hand (a plan that names none): nothing to draw.
  EXPECT_TRUE(GraspSceneJson(plan, object_, nullptr)["hand"].is_null());
}

TEST_F(ViewerPageWriter, PageEmbedsEverythingAndEscapesScriptText) {
  if (ViewerThreeVersion().empty()) {
    // Without the bundle (no node at build time) the writer must say so, not write half a page.
    EXPECT_THROW(GraspPageHtml(BoxPlan(), object_, &hand_), std::runtime_error);
    return;
  }
  json plan = BoxPlan();
  plan["object"]["source"] = "evil</script><script>alert(1)</script>.obj";
  std::string html = GraspPageHtml(plan, object_, &hand_);
  size_t count = 0;
  for (size_t p = html.find("</script>"); p != std::string::npos;
       p = html.find("</script>", p + 1)) {
    ++count;
  }
  EXPECT_EQ(count, 2u);  // the scene JSON and the bundle, nothing from the source name
  EXPECT_EQ(html.find("@@SCENE@@"), std::string::npos);
  EXPECT_EQ(html.find("@@SCRIPT@@"), std::string::npos);
  GraspPageOptions options;
  options.title = "<b>J & eps</b>";
  html = GraspPageHtml(plan, object_, &hand_, options);
  EXPECT_NE(html.find("<h1>&lt;b&gt;J &amp; eps&lt;/b&gt; "), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
}

}  // namespace
}  // namespace trigrasp::json

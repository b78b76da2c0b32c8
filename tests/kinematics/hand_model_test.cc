#include "kinematics/hand_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "kinematics/forward_kinematics.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::kinematics {
namespace {

std::string TempPath(const std::string& name) {
  const std::string dir = std::string(TRIGRASP_BINARY_DIR) + "/kinematics_test_tmp";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

void WriteFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(HandModel, BundledHandsHaveTheDocumentedStructure) {
  const HandModel b8 = LoadHand("barrett8");
  EXPECT_EQ(b8.num_dofs(), 8);
  EXPECT_EQ(b8.num_joints(), 8);
  EXPECT_EQ(b8.root_link_name(), "bh_base_link");
  const HandModel b282 = LoadHand("bh282");
  EXPECT_EQ(b282.num_dofs(), 4);  // spread + 3 proximals
  EXPECT_EQ(b282.num_joints(), 8);
  const std::vector<std::string> expected_dofs = {"bh_j11_joint", "bh_j12_joint", "bh_j22_joint",
                                                  "bh_j32_joint"};
  EXPECT_EQ(b282.dof_names(), expected_dofs);
  const HandModel b280 = LoadHand("bh280");
  EXPECT_EQ(b280.num_dofs(), 4);
  EXPECT_EQ(b280.num_joints(), 8);
  EXPECT_EQ(b280.num_links(), 12);  // palm, 3 knuckle-less F3 + 2x3 F1/F2 + three fixed k4 frames
  for (const HandModel* m : {&b8, &b282, &b280}) {
    ASSERT_EQ(m->fingers().size(), 3u);
    EXPECT_GE(m->fingers()[0].spread_dof, 0);
    EXPECT_GE(m->fingers()[1].spread_dof, 0);
    EXPECT_EQ(m->fingers()[2].spread_dof, -1);  // the thumb has no spread joint
    EXPECT_EQ(m->thumb(), 2);
    for (const char* j : {"bh_j11_joint", "bh_j12_joint", "bh_j13_joint", "bh_j21_joint",
                          "bh_j22_joint", "bh_j23_joint", "bh_j32_joint", "bh_j33_joint"}) {
      EXPECT_GE(m->JointIndex(j), 0) << m->name() << " " << j;
    }
  }
  // SDH (SOURCES.md): 8 revolute joints, the knuckle mimic leaves 7 dofs; F3 the thumb.
  const HandModel sdh = LoadHand("sdh");
  EXPECT_EQ(sdh.num_joints(), 8);
  EXPECT_EQ(sdh.num_dofs(), 7);
  EXPECT_EQ(sdh.root_link_name(), "sdh_palm_link");
  EXPECT_EQ(sdh.fingers()[sdh.thumb()].name, "F3");
  EXPECT_EQ(sdh.fingers()[0].spread_dof, sdh.fingers()[1].spread_dof);  // one knuckle motor
  // KG-3: 6 revolute joints, each tip held by its multiplier-0 coupling: 3 dofs, one per
  // finger; F3 (the URDF's finger 1, alone on +x) the thumb.
  const HandModel kg3 = LoadHand("kg3");
  EXPECT_EQ(kg3.num_joints(), 6);
  EXPECT_EQ(kg3.num_dofs(), 3);
  EXPECT_EQ(kg3.fingers()[kg3.thumb()].name, "F3");
  EXPECT_EQ(kg3.pad(PadId::kF3Tip).link_name, "j2n6s300_link_finger_tip_1");
  for (const Finger& f : kg3.fingers()) {
    EXPECT_EQ(f.spread_joint, -1);
    ASSERT_EQ(f.flex_joints.size(), 2u);
    EXPECT_EQ(kg3.joint_multiplier()[f.flex_joints[1]], 0.0);
    EXPECT_EQ(f.proximal_dof, f.distal_dof);
  }
  EXPECT_EQ(BundledHandNames(),
            (std::vector<std::string>{"barrett8", "bh282", "bh280", "sdh", "kg3"}));
}

// Couplings as the bh282 URDF says: bh_j21 mimics bh_j11 (x1), bh_jk3 = 0.3442622950819672 bh_jk2.
TEST(HandModel, Bh282CouplingsFollowUrdfMimic) {
  const HandModel m = LoadHand("bh282");
  Eigen::VectorXd q(4);
  q << 0.3, 1.0, 1.5, 2.0;  // j11, j12, j22, j32
  const Eigen::VectorXd v = m.JointValues(q);
  EXPECT_DOUBLE_EQ(v[m.JointIndex("bh_j21_joint")], 0.3);
  EXPECT_DOUBLE_EQ(v[m.JointIndex("bh_j13_joint")], 0.3442622950819672 * 1.0);
  EXPECT_DOUBLE_EQ(v[m.JointIndex("bh_j23_joint")], 0.3442622950819672 * 1.5);
  EXPECT_DOUBLE_EQ(v[m.JointIndex("bh_j33_joint")], 0.3442622950819672 * 2.0);
  Eigen::VectorXd back;
  std::string error;
  ASSERT_TRUE(m.DofsFromJointValues(v, &back, &error)) << error;
  EXPECT_LT((back - q).norm(), 1e-15);
  Eigen::VectorXd bad = v;
  bad[m.JointIndex("bh_j13_joint")] += 0.1;
  EXPECT_FALSE(m.DofsFromJointValues(bad, &back, &error));
  EXPECT_NE(error.find("bh_j13_joint"), std::string::npos);
  // Limits: the proximal range [0, 2.44] maps the distal joint onto [0, 0.84] (its URDF limit),
  // so the intersection leaves the proximal range whole (up to the 1e-9 rounding slack).
  EXPECT_NEAR(m.q_upper()[1], 2.44, 1e-8);
  EXPECT_DOUBLE_EQ(m.q_lower()[1], 0.0);
  EXPECT_DOUBLE_EQ(m.q_upper()[0], 3.1416);
}

TEST(HandModel, Barrett8JointsAreIndependent) {
  const HandModel m = LoadHand("barrett8");
  EXPECT_TRUE(m.coupling().isApprox(Eigen::MatrixXd::Identity(8, 8)));
  EXPECT_DOUBLE_EQ(m.q_upper()[m.JointIndex("bh_j13_joint")], 0.84);
}

// Pads derived from the meshes lie on the support plane of the link's convex hull along their
// normal (the hull keeps the mesh's extreme vertices, so the support values agree to rounding),
// and the fingertip pads sit near the tip (more than 3 cm from the distal joint axis; the
// distal link reaches 5.9 cm from it).
TEST(HandModel, DerivedPadsLieOnTheHullSupportPlane) {
  for (const char* name : {"barrett8", "bh282", "bh280"}) {
    const HandModel m = LoadHand(name);
    for (int p = 0; p < kNumPads; ++p) {
      const Pad& pad = m.pad(PadId(p));
      const LinkHull& hull = m.link(pad.link).hull;
      ASSERT_FALSE(hull.empty()) << name << " " << PadName(PadId(p));
      EXPECT_NEAR(pad.nhat_LP.norm(), 1.0, 1e-12);
      if (PadId(p) == PadId::kPalm) continue;  // bh280 palm is restricted to a region
      const double support = (pad.nhat_LP.transpose() * hull.vertices).maxCoeff();
      EXPECT_NEAR(pad.nhat_LP.dot(pad.p_LP), support, 1e-9) << name << " " << PadName(PadId(p));
    }
    for (PadId tip : {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip}) {
      const Pad& pad = m.pad(tip);
      const Eigen::Vector3d a = m.link(pad.link).axis_J;
      EXPECT_GT((pad.p_LP - a * a.dot(pad.p_LP)).norm(), 0.03) << name;
    }
    EXPECT_NEAR(m.pad(PadId::kPalm).nhat_LP.z(), 1.0, 1e-12);
    EXPECT_EQ(m.pad(PadId::kPalm).link_name, "bh_base_link");
  }
}

// The hull contains every collision-mesh vertex (Qhull's facet planes have outward normals;
// 1e-9 m covers Qhull's own roundoff for coordinates ~0.1 m).
TEST(HandModel, HullsContainTheirMeshes) {
  const HandModel m = LoadHand("bh282");
  for (const Link& link : m.links()) {
    if (link.hull.empty()) continue;
    const Eigen::Matrix3Xd v =
        link.X_LV * meshes::LoadMeshVertices(link.visual_mesh);  // visual = collision here
    const Eigen::MatrixXd normals = link.hull.planes.topRows<3>().transpose();
    const Eigen::VectorXd offsets = link.hull.planes.row(3).transpose();
    double worst = -1;
    for (int i = 0; i < v.cols(); ++i) {
      worst = std::max(worst, (normals * v.col(i) + offsets).maxCoeff());
    }
    EXPECT_LT(worst, 1e-9) << link.name;
    // Triangles are outward: their normals agree with their facet planes.
    for (int t = 0; t < link.hull.triangles.cols(); ++t) {
      const Eigen::Vector3d a = link.hull.vertices.col(link.hull.triangles(0, t));
      const Eigen::Vector3d b = link.hull.vertices.col(link.hull.triangles(1, t));
      const Eigen::Vector3d c = link.hull.vertices.col(link.hull.triangles(2, t));
      EXPECT_GE((b - a).cross(c - a).dot(link.hull.planes.col(t).head<3>()), 0) << link.name;
    }
    EXPECT_GE(link.hull.samples.cols(), link.hull.vertices.cols() / 4);
  }
}

TEST(HandModel, PadNames) {
  for (int p = 0; p < kNumPads; ++p) {
    EXPECT_EQ(PadFromName(PadName(PadId(p))), PadId(p));
  }
  EXPECT_EQ(PadFinger(PadId::kF3Inner), "F3");
  EXPECT_EQ(PadFinger(PadId::kPalm), "palm");
  EXPECT_FALSE(PadFromName("F4_tip").has_value());
}

// A hand that is not a Barrett: three one-joint fingers made of URDF boxes, with a description
// coupling F2 to F1 (x -1, beyond URDF mimic) and explicit pads.
constexpr char kToyUrdf[] = R"(<?xml version="1.0"?>
<robot name="toy">
  <link name="palm"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="f1"><collision><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.01 0.01"/></geometry></collision></link>
  <link name="f2"><collision><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.01 0.01"/></geometry></collision></link>
  <link name="f3"><collision><origin xyz="0.03 0 0"/><geometry><cylinder radius="0.005" length="0.06"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="palm"/><child link="f1"/>
    <origin xyz="0.05 0.02 0.01"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="palm"/><child link="f2"/>
    <origin xyz="0.05 -0.02 0.01"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="prismatic"><parent link="palm"/><child link="f3"/>
    <origin xyz="-0.05 0 0.01" rpy="0 0 3.141592653589793"/><axis xyz="1 0 0"/><limit lower="0" upper="0.02" effort="1" velocity="1"/></joint>
</robot>
)";

constexpr char kToyDescription[] = R"({
  "name": "toy", "urdf": "toy.urdf",
  "couplings": [{"joint": "j2", "follows": "j1", "multiplier": -1, "offset": 0.1}],
  "fingers": [
    {"name": "F1", "links": ["f1"], "proximal_joint": "j1",
     "tip_pad": {"link": "f1", "point": [0.06, 0, 0], "normal": [0, 0, 2]},
     "inner_pad": {"link": "f1", "direction": [0, 0, -1]}},
    {"name": "F2", "links": ["f2"], "proximal_joint": "j2",
     "tip_pad": {"link": "f2", "point": [0.06, 0, 0], "normal": [0, 0, -1]},
     "inner_pad": {"link": "f2", "point": [0.03, 0, 0], "normal": [0, 0, -1]}},
    {"name": "F3", "links": ["f3"], "proximal_joint": "j3",
     "tip_pad": {"link": "f3", "point": [0.06, 0, 0], "normal": [1, 0, 0]},
     "inner_pad": {"link": "f3", "point": [0.03, 0, 0], "normal": [0, 0, 1]}}
  ],
  "palm": {"link": "palm", "direction": [0, 0, 1]}
})";

TEST(HandModel, AnyUrdfHandWithADescription) {
  WriteFile(TempPath("toy.urdf"), kToyUrdf);
  WriteFile(TempPath("toy.json"), kToyDescription);
  const HandModel m = LoadHand(TempPath("toy.json"));
  EXPECT_EQ(m.num_joints(), 3);
  EXPECT_EQ(m.num_dofs(), 2);  // j1, j3; j2 = 0.1 - j1
  // j2 in [-1, 1] and j2 = 0.1 - j1 -> j1 in [-0.9, 1.1]; with j1's own [-1, 1]: [-0.9, 1].
  EXPECT_NEAR(m.q_lower()[0], -0.9, 1e-8);
  EXPECT_NEAR(m.q_upper()[0], 1.0, 1e-12);
  EXPECT_NEAR(m.pad(PadId::kF1Tip).nhat_LP.z(), 1.0, 1e-15);  // normalised
  // Inner pad of F1 from the box: bottom face z = -0.005, centred at x = 0.03.
  EXPECT_LT((m.pad(PadId::kF1Inner).p_LP - Eigen::Vector3d(0.03, 0, -0.005)).norm(), 1e-12);
  // Palm pad: top face of the 0.1 x 0.1 x 0.02 box.
  EXPECT_LT((m.pad(PadId::kPalm).p_LP - Eigen::Vector3d(0, 0, 0.01)).norm(), 1e-12);

  // FK: j1 = 0.5 rotates F1 about +y at (0.05, 0.02, 0.01): the tip (0.06, 0, 0) goes to
  // (0.05 + 0.06 cos 0.5, 0.02, 0.01 - 0.06 sin 0.5). j3 = 0.01 slides F3 (turned by pi about z)
  // along its x: the tip at (-0.05 - 0.07, 0, 0.01).
  HandData d(m);
  Eigen::VectorXd q(2);
  q << 0.5, 0.01;
  ForwardKinematics(m, q, &d);
  EXPECT_LT((d.pads[0].p_HP -
             Eigen::Vector3d(0.05 + 0.06 * std::cos(0.5), 0.02, 0.01 - 0.06 * std::sin(0.5)))
                .norm(),
            1e-12);
  EXPECT_LT((d.pads[2].p_HP - Eigen::Vector3d(-0.12, 0, 0.01)).norm(), 1e-12);
  EXPECT_NEAR(d.joint_values[m.JointIndex("j2")], 0.1 - 0.5, 1e-15);
}

TEST(HandModel, BadInputNamesTheProblem) {
  auto expect_error = [](const std::string& json, const std::string& needle) {
    WriteFile(TempPath("toy.urdf"), kToyUrdf);
    WriteFile(TempPath("bad.json"), json);
    try {
      LoadHand(TempPath("bad.json"));
      ADD_FAILURE() << "no exception for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  std::string good = kToyDescription;
  expect_error("{", "invalid JSON");
  expect_error(R"({"name": "x"})", "urdf");
  auto replace = [&](const std::string& a, const std::string& b) {
    std::string s = good;
    s.replace(s.find(a), a.size(), b);
    return s;
  };
  expect_error(replace("\"toy.urdf\"", "\"missing.urdf\""), "missing.urdf");
  expect_error(replace("[\"f1\"]", "[\"nope\"]"), "fingers[0].links");
  expect_error(replace("\"follows\": \"j1\"", "\"follows\": \"jx\""), "jx");
  expect_error(replace("\"name\": \"F2\"", "\"name\": \"F1\""), "fingers[1].name");
  expect_error(replace("\"name\": \"F2\"", "\"name\": \"palm\""), "fingers[1].name");
  expect_error(replace("\"normal\": [0, 0, 2]", "\"normal\": [0, 0, 0]"), "tip_pad.normal");
  EXPECT_THROW(LoadHand("no_such_hand"), std::invalid_argument);
}

// A malformed URDF: urdfdom's own error goes into the exception, nothing is printed.
TEST(HandModel, MalformedUrdfIsReportedWithoutPrinting) {
  WriteFile(TempPath("broken.urdf"),
            R"(<robot name="b"><link name="a"/><link name="c"/><joint name="j" type="revolute">)"
            R"(<parent link="a"/><child link="c"/></joint></robot>)");
  std::string desc = kToyDescription;
  desc.replace(desc.find("toy.urdf"), 8, "broken.urdf");
  WriteFile(TempPath("broken.json"), desc);
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  try {
    LoadHand(TempPath("broken.json"));
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("broken.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("limits"), std::string::npos) << e.what();
  }
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace trigrasp::kinematics

// The hand description: fingers with flex chains and closing signs, spread joints, roles, pads on
// any link, preshapes, held joints, and what the loader derives when the description is silent.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_geometry.h"
#include "kinematics/hand_model.h"

namespace trigrasp::kinematics {
namespace {

using nlohmann::json;

std::string TempPath(const std::string& name) {
  const std::string dir = std::string(TRIGRASP_BINARY_DIR) + "/kinematics_description_tmp";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string BundledPath(const std::string& name) {
  return std::string(TRIGRASP_SOURCE_DIR) + "/kinematics/hands/" + name + ".json";
}

std::string FixturePath(const std::string& file) {
  return std::string(TRIGRASP_SOURCE_DIR) + "/tests/kinematics/data/" + file;
}

// A bundled description as JSON with its URDF path made absolute (so a variant can be written
// anywhere).
json BundledJson(const std::string& name) {
  json d = json::parse(ReadText(BundledPath(name)));
  d["urdf"] = LoadHand(name).urdf_path();
  return d;
}

HandModel LoadJson(const json& d, const std::string& file) {
  std::ofstream(TempPath(file)) << d.dump(2);
  return LoadHand(TempPath(file));
}

Eigen::VectorXd RandomQ(const HandModel& m, std::mt19937_64* rng) {
  Eigen::VectorXd q(m.num_dofs());
  for (int d = 0; d < m.num_dofs(); ++d) {
    q[d] = std::uniform_real_distribution<double>(m.q_lower()[d], m.q_upper()[d])(*rng);
  }
  return q;
}

// Every link pose and pad of two hands agree exactly (same arithmetic on the same URDF).
void ExpectSameHand(const HandModel& a, const HandModel& b) {
  ASSERT_EQ(a.num_links(), b.num_links());
  ASSERT_EQ(a.num_dofs(), b.num_dofs());
  ASSERT_EQ(a.num_pads(), b.num_pads());
  EXPECT_EQ(a.dof_names(), b.dof_names());
  for (int p = 0; p < a.num_pads(); ++p) {
    EXPECT_EQ(a.pad(p).link, b.pad(p).link) << p;
    EXPECT_EQ(a.pad(p).p_LP, b.pad(p).p_LP) << a.name() << " pad " << p;
    EXPECT_EQ(a.pad(p).nhat_LP, b.pad(p).nhat_LP) << a.name() << " pad " << p;
  }
  HandData da(a), db(b);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = RandomQ(a, &rng);
    ForwardKinematics(a, q, &da);
    ForwardKinematics(b, q, &db);
    for (int l = 0; l < a.num_links(); ++l) {
      EXPECT_EQ(da.X_HL[l].matrix(), db.X_HL[l].matrix()) << a.link(l).name;
    }
    for (int p = 0; p < a.num_pads(); ++p) {
      EXPECT_EQ(da.pads[p].p_HP, db.pads[p].p_HP);
      EXPECT_EQ(da.pads[p].Jp_q, db.pads[p].Jp_q);
    }
  }
}

// The older form (fingers F1, F2, F3 with proximal_joint/distal_joint; no thumb, closing,
// preshapes) still loads and gives the same hand as the bundled description in today's form.
TEST(HandDescription, OlderFormGivesTheSameHand) {
  for (const char* name : {"barrett8", "bh282", "bh280", "sdh"}) {
    json d = BundledJson(name);
    d.erase("thumb");
    d.erase("preshapes");
    for (json& f : d["fingers"]) {
      f["proximal_joint"] = f["flex_joints"][0];
      f["distal_joint"] = f["flex_joints"][1];
      f.erase("flex_joints");
      f.erase("closing");
    }
    const HandModel older = LoadJson(d, std::string(name) + "_older.json");
    const HandModel bundled = LoadHand(name);
    ExpectSameHand(older, bundled);
    EXPECT_EQ(older.thumb(), 2);
    EXPECT_TRUE(older.warnings().empty()) << older.warnings().front();
  }
}

// Closing signs and the thumb from the geometry agree with what the sources say (and the bundled
// descriptions spell out): positive flexion closes every bundled hand's fingers; the thumb is
// the Barretts' and the SDH's finger without a spread joint, the KG-3's lone finger on +x.
TEST(HandDescription, GeometryGivesTheDocumentedClosingSignsAndThumb) {
  for (const std::string& name : BundledHandNames()) {
    json d = BundledJson(name);
    d.erase("thumb");
    for (json& f : d["fingers"]) f.erase("closing");
    const HandModel derived = LoadJson(d, name + "_derived.json");
    const HandModel bundled = LoadHand(name);
    EXPECT_EQ(derived.thumb(), bundled.thumb()) << name;
    for (size_t f = 0; f < 3; ++f) {
      EXPECT_EQ(derived.fingers()[f].closing_signs,
                std::vector<int>(derived.fingers()[f].flex_joints.size(), 1))
          << name << " finger " << f;
    }
    ExpectSameHand(derived, bundled);
  }
}

// An SDH whose F1 flex axes point the other way: the geometry says those joints close when they
// decrease, the "closing" pads land on the same faces, and negating F1's flex angles gives the
// same FK as the bundled hand.
TEST(HandDescription, FlippedAxesGiveNegativeClosingSignsAndTheSamePads) {
  const HandModel sdh = LoadHand("sdh");
  std::string urdf = ReadText(sdh.urdf_path());
  const std::string dir = std::filesystem::path(sdh.urdf_path()).parent_path().string();
  for (size_t at = urdf.find("filename=\"meshes/"); at != std::string::npos;
       at = urdf.find("filename=\"meshes/", at + 1)) {
    urdf.replace(at, 10, "filename=\"" + dir + "/");
  }
  for (const char* joint : {"sdh_finger_12_joint", "sdh_finger_13_joint"}) {
    const size_t j = urdf.find(std::string("<joint name=\"") + joint);
    const size_t axis = urdf.find("<axis xyz=\"0 1 0\" />", j);
    ASSERT_NE(axis, std::string::npos);
    urdf.replace(axis, 20, "<axis xyz=\"0 -1 0\" />");
  }
  std::ofstream(TempPath("sdh_flipped.urdf")) << urdf;
  json d = BundledJson("sdh");
  d["urdf"] = TempPath("sdh_flipped.urdf");
  for (json& f : d["fingers"]) f.erase("closing");
  const HandModel flipped = LoadJson(d, "sdh_flipped.json");
  EXPECT_EQ(flipped.fingers()[0].closing_signs, (std::vector<int>{-1, -1}));
  EXPECT_EQ(flipped.fingers()[1].closing_signs, (std::vector<int>{1, 1}));
  EXPECT_EQ(flipped.dof_closing_sign(flipped.fingers()[0].proximal_dof), -1);
  for (int p = 0; p < sdh.num_pads(); ++p) {
    EXPECT_LT((flipped.pad(p).p_LP - sdh.pad(p).p_LP).norm(), 1e-15) << p;
    EXPECT_LT((flipped.pad(p).nhat_LP - sdh.pad(p).nhat_LP).norm(), 1e-15) << p;
  }
  HandData a(sdh), b(flipped);
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q = RandomQ(sdh, &rng);
    ForwardKinematics(sdh, q, &a);
    for (int j : sdh.fingers()[0].flex_joints) q[sdh.joint_dof()[j]] *= -1;
    ForwardKinematics(flipped, q, &b);
    for (int p = 0; p < sdh.num_pads(); ++p) {
      EXPECT_LT((a.pads[p].p_HP - b.pads[p].p_HP).norm(), 1e-15);
    }
  }
}

// The scissor fixture: fingers A, B, C (no F1-F3 names), three flex joints each, B and C on
// scissor joints turning about the approach, C's axes reversed and its first joint unable to
// reach 0. Everything but the links and one extra pad is derived.
TEST(HandDescription, ScissorHandIsDerivedFromItsGeometry) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const HandModel m = LoadHand(FixturePath("scissor3.json"));
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(m.num_dofs(), 10);                  // 9 flex + one scissor (scissor_c mimics scissor_b)
  EXPECT_EQ(m.fingers()[m.thumb()].name, "A");  // the only finger without a spread joint
  EXPECT_EQ(m.pair(), (std::array<int, 2>{1, 2}));
  EXPECT_EQ(m.joint_names()[m.fingers()[1].spread_joint], "scissor_b");
  EXPECT_EQ(m.joint_names()[m.fingers()[2].spread_joint], "scissor_c");
  EXPECT_EQ(m.fingers()[1].spread_dof, m.fingers()[2].spread_dof);
  EXPECT_TRUE(m.is_spread_dof(m.fingers()[1].spread_dof));
  for (int f = 0; f < 3; ++f) {
    ASSERT_EQ(m.fingers()[f].flex_joints.size(), 3u);
    EXPECT_EQ(m.fingers()[f].closing_signs, std::vector<int>(3, f == 2 ? -1 : 1)) << f;
  }
  // Role pads: F1, F2 = B, C (the pair, description order), F3 = the thumb A.
  EXPECT_EQ(m.pad(PadId::kF1Tip).name, "B_tip");
  EXPECT_EQ(m.pad(PadId::kF3Tip).name, "A_tip");
  EXPECT_EQ(m.PadFingerName(PadId::kF3Inner), "A");
  EXPECT_EQ(m.PadFingerName(PadId::kPalm), "palm");
  EXPECT_EQ(m.pad(PadId::kF2Tip).link_name, "C_3");    // default: the last flex link
  EXPECT_EQ(m.pad(PadId::kF2Inner).link_name, "C_1");  // default: the first flex link
  ASSERT_EQ(m.num_pads(), 8);
  EXPECT_EQ(m.pad(7).name, "B_mid");
  EXPECT_EQ(m.pad(7).finger, 1);
  // "closing" on a box: the face the link turns towards. B at q = 0 points up and closes towards
  // -x: its tip pad is the -x face of the 2 cm wide box (x = 0.04 - 0.01), normal -x.
  HandData d(m);
  ForwardKinematics(m, Eigen::VectorXd::Zero(m.num_dofs()), &d);
  const int b_tip = static_cast<int>(PadId::kF1Tip);
  EXPECT_NEAR(d.pads[b_tip].p_HP.x(), 0.03, 1e-12);
  EXPECT_LT((d.pads[b_tip].nhat_HP - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  // The reference pose: q = 0 clamped, with the clamp reported as a warning.
  const int c1 = m.JointIndex("C_j1");
  EXPECT_DOUBLE_EQ(m.q_reference()[m.joint_dof()[c1]], -0.05);
  ASSERT_EQ(m.warnings().size(), 1u);
  EXPECT_NE(m.warnings()[0].find("C_j1"), std::string::npos);
  EXPECT_NE(m.warnings()[0].find("-0.05"), std::string::npos);
}

// Preshape rules: a spread angle is met by the spread joint, a flex fraction moves every flex dof
// that fraction of its travel towards closed, joint values are taken as given, and "enabled"
// and "default" do what they say.
TEST(HandDescription, PreshapeRulesAndDefaults) {
  json d = BundledJson("bh282");
  d["preshapes"] = {{"default", {{"flex", 0.5}}},
                    {"spherical", {{"spread_angle", 0.8}}},
                    {"pinch", {{"joints", {{"bh_j32_joint", 1.0}}}}},
                    {"palm_supported_pinch", {{"enabled", false}}}};
  const HandModel m = LoadJson(d, "bh282_rules.json");
  HandData data(m);
  const Preshape& sph = m.preshape("spherical");
  ForwardKinematics(m, sph.q, &data);
  // One spread dof moves both fingers; the URDF writes pi/2 as 1.5708 in their knuckle origins,
  // so they differ by 3.7e-6 rad and the least-squares spread leaves each that far off: 1e-5.
  for (int f : m.pair()) EXPECT_NEAR(PairFingerSpreadAngle(m, data, f), 0.8, 1e-5);
  EXPECT_FALSE(sph.explicit_values);
  const int prox = m.fingers()[0].proximal_dof;
  EXPECT_NEAR(sph.q[prox], 0.5 * m.q_upper()[prox], 1e-15);  // reference 0, closed = upper
  const Preshape& pinch = m.preshape("pinch");
  EXPECT_DOUBLE_EQ(pinch.q[m.fingers()[2].proximal_dof], 1.0);
  EXPECT_NEAR(pinch.q[m.fingers()[0].spread_dof], 0.0, 1e-9);  // default pinch: side by side
  // The thumb-supported pinch's default spread: F1 and F2 close at each other (pi/2).
  ForwardKinematics(m, m.preshape("thumb_supported_pinch").q, &data);
  for (int f : m.pair()) EXPECT_NEAR(PairFingerSpreadAngle(m, data, f), M_PI / 2, 1e-5);
  EXPECT_FALSE(m.preshape("palm_supported_pinch").enabled);
  EXPECT_TRUE(m.preshape("spherical").enabled);
  EXPECT_THROW(m.preshape("power"), std::invalid_argument);
  // The bundled Barrett preshapes are all explicit.
  for (std::string_view t : kPreshapeGraspTypes) {
    EXPECT_TRUE(LoadHand("barrett8").preshape(t).explicit_values) << t;
  }
}

// Without preshapes, each finger starts at the flex fraction that turns its tip pad's normal
// perpendicular to the approach (pads facing across the hand), at most half-way closed.
TEST(HandDescription, DefaultPreshapeTurnsThePadsAcrossTheHand) {
  for (const std::string& path : {BundledPath("sdh"), FixturePath("scissor3.json")}) {
    const HandModel m = LoadHand(path);
    HandData d(m);
    for (std::string_view t : kPreshapeGraspTypes) {
      ForwardKinematics(m, m.preshape(t).q, &d);
      for (const Finger& f : m.fingers()) {
        // Bisection to 2^-40 of a 0.05 step: the tilt is met to ~1e-12.
        EXPECT_NEAR(d.pads[f.tip_pad].nhat_HP.dot(m.approach()), 0, 1e-9) << path << " " << t;
      }
    }
  }
  // The KG-3's tip pads face across the hand only when nearly closed: half-way it is.
  const HandModel kg3 = LoadHand("kg3");
  for (const Finger& f : kg3.fingers()) {
    EXPECT_NEAR(kg3.preshape("pinch").q[f.proximal_dof], 0.5 * kg3.q_upper()[f.proximal_dof],
                1e-15);
  }
}

// A joint coupled with multiplier 0 is held at its offset: it follows no dof, limits no dof, and
// a value other than the offset contradicts the coupling.
TEST(HandDescription, HeldJointStaysAtItsOffset) {
  const HandModel m = LoadHand("kg3");
  const int tip = m.JointIndex("j2n6s300_joint_finger_tip_2");
  const int prox = m.JointIndex("j2n6s300_joint_finger_2");
  EXPECT_DOUBLE_EQ(m.q_upper()[m.joint_dof()[prox]], 1.51);  // the URDF limit, not the tip's
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    EXPECT_EQ(m.JointValues(RandomQ(m, &rng))[tip], 0.0);
  }
  Eigen::VectorXd v = m.JointValues(m.q_reference());
  v[tip] = 0.2;
  std::string error;
  EXPECT_FALSE(m.DofsFromJointValues(v, nullptr, &error));
  EXPECT_NE(error.find("j2n6s300_joint_finger_tip_2"), std::string::npos) << error;
  // Held outside its limits [0, 2]: bad input naming the joint.
  json d = BundledJson("kg3");
  d["couplings"][1]["offset"] = -0.5;
  try {
    LoadJson(d, "kg3_bad_hold.json");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("j2n6s300_joint_finger_tip_2"), std::string::npos)
        << e.what();
  }
}

TEST(HandDescription, BadFieldsNameTheProblem) {
  auto expect_error = [](json d, const std::string& needle) {
    try {
      LoadJson(d, "bad.json");
      ADD_FAILURE() << "no exception for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const json sdh = BundledJson("sdh");
  json d = sdh;
  d["fingers"][0]["closing"] = {1};
  expect_error(d, "fingers[0].closing");
  d = sdh;
  d["fingers"][1]["closing"] = {1, 2};
  expect_error(d, "fingers[1].closing");
  d = sdh;
  d["fingers"][0]["flex_joints"] = {"sdh_finger_12_joint", "sdh_finger_22_joint"};
  expect_error(d, "does not move a link of this finger");
  d = sdh;
  d["fingers"][0]["spread_joint"] = "sdh_finger_12_joint";
  expect_error(d, "also a flex joint");
  d = sdh;
  d["fingers"][0]["flex_joints"] = {"a", "b", "c", "d", "e"};
  expect_error(d, "at most 4");
  d = sdh;
  d["thumb"] = "F4";
  expect_error(d, "thumb");
  d = sdh;
  d["preshapes"] = {{"power", json::object()}};
  expect_error(d, "preshapes.power");
  d = sdh;
  d["preshapes"] = {{"pinch", {{"joints", {{"sdh_knuckle_joint", 2.0}}}}}};
  expect_error(d, "preshapes.pinch.joints.sdh_knuckle_joint");
  d = sdh;
  d["preshapes"] = {{"pinch", {{"flex", 1.5}}}};
  expect_error(d, "preshapes.pinch.flex");
  d = sdh;
  d["preshapes"] = {{"pinch", {{"spread", 1.0}}}};
  expect_error(d, "preshapes.pinch.spread");
  d = sdh;
  d["fingers"][1]["pads"] = {
      {{"name", "F1_tip"}, {"link", "sdh_finger_22_link"}, {"direction", "closing"}}};
  expect_error(d, "two pads named F1_tip");
  d = sdh;
  d["palm"] = {{"link", "sdh_finger_12_link"}, {"direction", {0, 0, 1}}};
  expect_error(d, "palm");
  json kg3 = BundledJson("kg3");
  kg3["preshapes"] = {{"pinch", {{"joints", {{"j2n6s300_joint_finger_tip_1", 0.1}}}}}};
  expect_error(kg3, "held at a constant");
}

}  // namespace
}  // namespace trigrasp::kinematics

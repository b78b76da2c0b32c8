// Forward kinematics checked against an independent implementation: MuJoCo's own URDF importer
// and mj_kinematics on the same URDF files, link by link, for every bundled hand and the scissor
// fixture. And the pads against the link meshes: every fingertip pad lies on its link's collision
// mesh and its normal points out of the link.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <regex>
#include <sstream>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_model.h"
#include "meshes/signed_distance.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::kinematics {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> HandsToCheck() {
  std::vector<std::string> hands = BundledHandNames();
  hands.push_back(std::string(TRIGRASP_SOURCE_DIR) + "/tests/kinematics/data/scissor3.json");
  return hands;
}

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// MuJoCo model of a hand's URDF with its geometry removed (kinematics only): every link becomes
// a body (fusestatic off keeps the fixed ones), masses are bounded so massless links compile.
std::unique_ptr<mjModel, MjDeleter> LoadUrdfInMujoco(const std::string& urdf_path) {
  std::string urdf = ReadText(urdf_path);
  urdf = std::regex_replace(urdf, std::regex(R"(<(visual|collision)>[\s\S]*?</\1>)"), "");
  const size_t robot = urdf.find('>', urdf.find("<robot"));
  urdf.insert(robot + 1,
              "<mujoco><compiler fusestatic=\"false\" boundmass=\"1e-6\" "
              "boundinertia=\"1e-12\" balanceinertia=\"true\"/></mujoco>");
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "hand.urdf";
  EXPECT_EQ(mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(urdf.size())), 0);
  const int index = mj_findFileVFS(vfs.get(), file);
  std::copy(urdf.begin(), urdf.end(), static_cast<char*>(vfs->filedata[index]));
  std::array<char, 1000> error{};
  mjModel* m = mj_loadXML(file, vfs.get(), error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(vfs.get());
  EXPECT_NE(m, nullptr) << urdf_path << ": " << error.data();
  return std::unique_ptr<mjModel, MjDeleter>(m);
}

// Random joint vectors within the limits: every link's pose from ForwardKinematics equals
// MuJoCo's body pose (xpos, xmat) after mj_kinematics with the same joint values (mimic joints
// set from the couplings). Both are double-precision chains of at most five transforms on
// lengths below 0.3 m: their rounding differences are ~1e-16 m per transform, so 1e-9 m
// (and 1e-9 in the rotation matrix entries) leaves six orders of magnitude of margin while any
// modelling difference (an axis, an origin, a joint order, rpy convention) shows as >= 1e-6.
TEST(UrdfCrossCheck, ForwardKinematicsMatchesMujoco) {
  for (const std::string& name : HandsToCheck()) {
    const HandModel hand = LoadHand(name);
    auto model = LoadUrdfInMujoco(hand.urdf_path());
    ASSERT_TRUE(model) << name;
    std::unique_ptr<mjData, MjDeleter> data(mj_makeData(model.get()));
    HandData d(hand);
    std::mt19937_64 rng(11);
    double worst_p = 0, worst_R = 0;
    for (int trial = 0; trial < 25; ++trial) {
      Eigen::VectorXd q(hand.num_dofs());
      for (int i = 0; i < q.size(); ++i) {
        q[i] = std::uniform_real_distribution<double>(hand.q_lower()[i], hand.q_upper()[i])(rng);
      }
      ForwardKinematics(hand, q, &d, FkLevel::kPoses);
      const Eigen::VectorXd values = hand.JointValues(q);
      for (int j = 0; j < hand.num_joints(); ++j) {
        const int id = mj_name2id(model.get(), mjOBJ_JOINT, hand.joint_names()[j].c_str());
        ASSERT_GE(id, 0) << hand.joint_names()[j];
        data->qpos[model->jnt_qposadr[id]] = values[j];
      }
      mj_kinematics(model.get(), data.get());
      for (int l = 0; l < hand.num_links(); ++l) {
        const int body = mj_name2id(model.get(), mjOBJ_BODY, hand.link(l).name.c_str());
        ASSERT_GE(body, 0) << name << " " << hand.link(l).name;
        const Eigen::Map<const Eigen::Vector3d> p(data->xpos + 3 * body);
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(data->xmat +
                                                                               9 * body);
        worst_p = std::max(worst_p, (p - d.X_HL[l].translation()).norm());
        worst_R = std::max(worst_R, (R - d.X_HL[l].linear()).cwiseAbs().maxCoeff());
      }
    }
    EXPECT_LT(worst_p, 1e-9) << name;
    EXPECT_LT(worst_R, 1e-9) << name;
    EXPECT_EQ(model->nbody - 1, hand.num_links()) << name;  // MuJoCo adds the world body
  }
}

// Each fingertip pad lies on its link's collision mesh and faces out of it: the pad point is
// within 0.5 mm of the mesh surface (derived pads sit on the support plane of a 0.5 mm vertex
// band, so the band's centroid can lie up to that far from the surface between its vertices),
// and 2 mm along the pad normal the point is outside the mesh and farther from it than the pad
// (the link lies behind the pad). Signed distances from meshes::MeshDistanceField on the
// URDF's collision mesh itself (not the hull).
TEST(UrdfCrossCheck, TipPadsLieOnTheirLinkMeshesFacingOut) {
  for (const std::string& name : BundledHandNames()) {
    const HandModel hand = LoadHand(name);
    for (PadId id : {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip}) {
      const Pad& pad = hand.pad(id);
      // The collision mesh named in the URDF for this link (visual and collision meshes of the
      // bundled fingertips are the same files, with zero origins).
      const std::string urdf = ReadText(hand.urdf_path());
      const std::regex link_re("<link name=\"" + pad.link_name +
                               "\">[\\s\\S]*?<collision>[\\s\\S]*?filename=\"([^\"]+)\"");
      std::smatch match;
      ASSERT_TRUE(std::regex_search(urdf, match, link_re)) << name << " " << pad.link_name;
      const std::string mesh_path =
          (std::filesystem::path(hand.urdf_path()).parent_path() / match[1].str()).string();
      meshes::MeshLoadOptions options;
      options.scale = 1.0;
      const meshes::TriangleMesh mesh = meshes::LoadMesh(mesh_path, options);
      const meshes::MeshDistanceField field(mesh);
      const double on = field.UnsignedDistance(pad.p_LP);
      EXPECT_LT(on, 5e-4) << name << " " << pad.name;
      const meshes::SignedDistanceResult out = field.SignedDistance(pad.p_LP + 2e-3 * pad.nhat_LP);
      EXPECT_GT(out.distance, 0) << name << " " << pad.name;
      EXPECT_GT(out.distance, on + 1e-3) << name << " " << pad.name;
    }
  }
}

}  // namespace
}  // namespace trigrasp::kinematics

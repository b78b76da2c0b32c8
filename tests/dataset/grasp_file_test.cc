// The HDF5 grasp file: write -> read gives back every field with bit-identical doubles (including
// +inf J, -0, subnormals and values with no short decimal form), UTF-8 strings and attribute
// order; the write is atomic (a refused or failed write leaves the target as it was and no
// temporary behind); bad content and bad files are refused naming the field.

#include "dataset/grasp_file.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "dataset/versions.h"

namespace trigrasp::dataset {
namespace {

namespace fs = std::filesystem;

// A fresh folder under the build tree, removed at the end.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(fs::path(TRIGRASP_BINARY_DIR) / "dataset_test_tmp" / name) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() { fs::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::vector<std::string> Entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path_)) out.push_back(e.path().filename());
    return out;
  }

 private:
  fs::path path_;
};

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Every double of a grasp, in a fixed order, for the bit-exact comparison (operator== would take
// -0 for 0).
std::vector<double> Doubles(const GraspRecord& g) {
  std::vector<double> v;
  for (const auto& p : g.preform) v.push_back(p.second);
  v.insert(v.end(), g.p_OH.data(), g.p_OH.data() + 3);
  v.insert(v.end(), g.quaternion_wxyz.data(), g.quaternion_wxyz.data() + 4);
  v.insert(v.end(), g.joints.data(), g.joints.data() + g.joints.size());
  for (const ContactRecord& c : g.contacts) {
    v.insert(v.end(), c.p_OC.data(), c.p_OC.data() + 3);
    v.insert(v.end(), c.nhat_OC.data(), c.nhat_OC.data() + 3);
  }
  for (double x :
       {g.J, g.J_normalized, g.epsilon, g.volume, g.max_penetration_m, g.max_reach_error_m}) {
    v.push_back(x);
  }
  if (g.physics) v.push_back(g.physics->max_push_held_g);
  return v;
}

void ExpectBitIdentical(const GraspFile& a, const GraspFile& b) {
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    const std::vector<double> x = Doubles(a.grasps[i]), y = Doubles(b.grasps[i]);
    ASSERT_EQ(x.size(), y.size()) << "grasp " << i;
    for (size_t k = 0; k < x.size(); ++k) {
      EXPECT_EQ(Bits(x[k]), Bits(y[k]))
          << "grasp " << i << " value " << k << ": " << x[k] << " vs " << y[k];
    }
  }
  for (int k = 0; k < 3; ++k) EXPECT_EQ(Bits(a.object_center[k]), Bits(b.object_center[k]));
  EXPECT_EQ(Bits(a.object_scale), Bits(b.object_scale));
  EXPECT_EQ(Bits(a.object_torque_scale), Bits(b.object_torque_scale));
}

Eigen::Vector4d UnitQuaternion(double angle, const Eigen::Vector3d& axis) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, axis.normalized()));
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

// Three grasps: a spherical one with J = +inf and awkward doubles, a palm-supported one with four
// contacts and UTF-8 link names, and one with an empty preform and a negative J.
GraspFile SampleFile(bool physics) {
  GraspFile f;
  f.object_source = "meshes/data/ycb/013_apple.obj";
  f.object_name = "013_apple";
  f.object_scale = 1.25;
  f.object_center = {0.1, -0.0, 1.0 / 3.0};
  f.object_torque_scale = 0.04321;
  f.hand = "barrett8";
  f.planner = "random";
  f.seed = std::numeric_limits<std::uint64_t>::max();
  f.status = "success";
  f.message = "3 grasps, best J 1.4 (µ = 0.5)";
  f.settings = {{"friction", 0.5},
                {"cone_edges", std::int64_t{8}},
                {"table", false},
                {"num_grasps", std::int64_t{-9223372036854775807LL - 1}},
                {"grasp_type", std::string("")},
                {"validate", true}};
  f.versions = BuildVersions();
  f.stats = {{"time_ms", 12.5}, {"quality_evaluations", std::int64_t{840}}};
  f.joint_names = {"spread_f1", "prox_f1", "dist_f1", "Gelenk-ä"};
  GraspRecord a;
  a.type = "spherical";
  a.preform = {
      {"angle", M_PI}, {"depth", 0.1}, {"spread", std::numeric_limits<double>::denorm_min()}};
  a.p_OH = {-0.0, 1e-300, 0.3};
  a.quaternion_wxyz = UnitQuaternion(0.7, {1, 2, 3});
  a.joints = Eigen::Vector4d(0, 1.0 / 7.0, -2.5, std::numeric_limits<double>::max());
  a.contacts = {{"F1", "finger_1_dist", {0.01, 0.02, 0.03}, Eigen::Vector3d(1, 2, 2) / 3.0},
                {"F2", "finger_2_dist", {-0.01, 0.02, 0.03}, {0, 1, 0}},
                {"F3", "finger_3_dist", {0, -0.02, 0.03}, {0, 0, -1}}};
  a.force_closure = true;
  a.J = std::numeric_limits<double>::infinity();
  a.J_normalized = 1;
  a.epsilon = 0.123456789012345678;
  a.volume = 5e-324;
  a.max_penetration_m = 0.0003;
  a.max_reach_error_m = 0.0002;
  GraspRecord b = a;
  b.type = "palm_supported_pinch";
  b.J = 1.4;
  b.J_normalized = 0.58;
  b.contacts.push_back({"palm", "Handfläche ✋", {0, 0, 0.05}, {0, 0, -1}});
  GraspRecord c = a;
  c.type = "pinch";
  c.preform.clear();
  c.contacts.resize(2);
  c.force_closure = false;
  c.J = -0.25;
  c.J_normalized = -0.25;
  c.epsilon = 0;
  if (physics) {
    a.physics = PhysicsRecord{true, "", 8};
    b.physics = PhysicsRecord{false, "+x", 0.5};
    c.physics = PhysicsRecord{false, "settle", 0};
  }
  f.grasps = {a, b, c};
  return f;
}

TEST(GraspFile, RoundTripIsBitExact) {
  ScratchDir dir("round_trip");
  for (bool physics : {false, true}) {
    const GraspFile in = SampleFile(physics);
    const std::string path = dir.File(physics ? "physics.h5" : "plain.h5");
    WriteGraspFile(path, in);
    const GraspFile out = ReadGraspFile(path);
    EXPECT_TRUE(out == in) << (physics ? "with physics" : "without physics");
    ExpectBitIdentical(in, out);
    EXPECT_EQ(out.seed, std::numeric_limits<std::uint64_t>::max());
    EXPECT_TRUE(std::isinf(out.grasps[0].J) && out.grasps[0].J > 0);
    EXPECT_TRUE(std::signbit(out.grasps[0].p_OH.x()));
    EXPECT_EQ(out.grasps[1].contacts[3].link, "Handfläche ✋");
    EXPECT_EQ(out.grasps[2].contacts.size(), 2u);
    EXPECT_TRUE(out.grasps[2].preform.empty());
    EXPECT_EQ(out.grasps[0].physics.has_value(), physics);
  }
}

TEST(GraspFile, AttributesKeepTypeAndOrder) {
  ScratchDir dir("attributes");
  const GraspFile in = SampleFile(false);
  WriteGraspFile(dir.File("a.h5"), in);
  const GraspFile out = ReadGraspFile(dir.File("a.h5"));
  ASSERT_EQ(out.settings.size(), in.settings.size());
  for (size_t i = 0; i < in.settings.size(); ++i) {
    EXPECT_EQ(out.settings[i].first, in.settings[i].first);
    EXPECT_EQ(out.settings[i].second.index(), in.settings[i].second.index())
        << in.settings[i].first;
    EXPECT_TRUE(out.settings[i].second == in.settings[i].second) << in.settings[i].first;
  }
  EXPECT_TRUE(out.versions == in.versions);
  ASSERT_GE(out.versions.size(), 3u);
  EXPECT_EQ(out.versions[0].first, "trigrasp");
}

TEST(GraspFile, NoGraspsRoundTrips) {
  ScratchDir dir("empty");
  GraspFile in = SampleFile(false);
  in.grasps.clear();
  in.status = "no_force_closure";
  WriteGraspFile(dir.File("e.h5"), in);
  const GraspFile out = ReadGraspFile(dir.File("e.h5"));
  EXPECT_TRUE(out == in);
  EXPECT_TRUE(out.grasps.empty());
}

TEST(GraspFile, VersionsNameTheLibraries) {
  const Attributes v = BuildVersions();
  auto find = [&](const std::string& name) -> std::string {
    for (const auto& [n, value] : v) {
      if (n == name) return std::get<std::string>(value);
    }
    return "";
  };
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  EXPECT_EQ(find("hdf5"),
            std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release));
  EXPECT_FALSE(find("trigrasp").empty());
  EXPECT_EQ(find("eigen").substr(0, 2), "3.");
  // The source tree is a git checkout here, so the build knew its commit (40 hex digits).
  const std::string commit = find("git_commit");
  ASSERT_GE(commit.size(), 40u);
  EXPECT_EQ(commit.substr(0, 40).find_first_not_of("0123456789abcdef"), std::string::npos);
}

TEST(GraspFile, ReplacesAnExistingFileAtomically) {
  ScratchDir dir("replace");
  const std::string path = dir.File("g.h5");
  GraspFile first = SampleFile(false);
  WriteGraspFile(path, first);
  GraspFile second = SampleFile(true);
  second.seed = 7;
  WriteGraspFile(path, second);
  EXPECT_TRUE(ReadGraspFile(path) == second);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"g.h5"});  // no temporary left
}

TEST(GraspFile, RefusedWriteLeavesTargetUntouched) {
  ScratchDir dir("refused");
  const std::string path = dir.File("g.h5");
  const GraspFile good = SampleFile(false);
  WriteGraspFile(path, good);
  GraspFile bad = good;
  bad.grasps[1].J_normalized = std::nan("");
  try {
    WriteGraspFile(path, bad);
    FAIL() << "NaN was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("grasps[1].quality"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(ReadGraspFile(path) == good);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"g.h5"});
}

TEST(GraspFile, WriteIntoMissingFolderFailsNamingThePath) {
  ScratchDir dir("missing");
  const std::string path = dir.File("no/such/folder/g.h5");
  try {
    WriteGraspFile(path, SampleFile(false));
    FAIL() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(GraspFile, ValidationNamesTheField) {
  struct Case {
    const char* expected;
    void (*spoil)(GraspFile*);
  };
  const Case cases[] = {
      {"grasps[0].joints: 3 values for 4 joint_names",
       [](GraspFile* f) { f->grasps[0].joints = Eigen::Vector3d::Zero(); }},
      {"grasps[2].physics", [](GraspFile* f) { f->grasps[2].physics.reset(); }},
      {"grasps[1].quaternion", [](GraspFile* f) { f->grasps[1].quaternion_wxyz *= 2; }},
      {"grasps[1].quaternion",
       [](GraspFile* f) { f->grasps[1].quaternion_wxyz = Eigen::Vector4d(-1, 0, 0, 0); }},
      {"grasps[0].quality.J", [](GraspFile* f) { f->grasps[0].J = -INFINITY; }},
      {"grasps[1].contacts[3]", [](GraspFile* f) { f->grasps[1].contacts[3].p_OC.x() = NAN; }},
      {"grasps[0].preform.depth", [](GraspFile* f) { f->grasps[0].preform[1].second = INFINITY; }},
      {"settings: duplicate name 'friction'",
       [](GraspFile* f) { f->settings.emplace_back("friction", 0.7); }},
      {"joint_names", [](GraspFile* f) { f->joint_names[3] = "prox_f1"; }},
      {"object.torque_scale", [](GraspFile* f) { f->object_torque_scale = 0; }},
  };
  for (const Case& c : cases) {
    GraspFile f = SampleFile(true);
    c.spoil(&f);
    EXPECT_NE(ValidateGraspFile(f).find(c.expected), std::string::npos)
        << "expected '" << c.expected << "', got '" << ValidateGraspFile(f) << "'";
  }
  EXPECT_EQ(ValidateGraspFile(SampleFile(true)), "");
}

TEST(GraspFile, ReadRefusesForeignAndDamagedFiles) {
  ScratchDir dir("foreign");
  auto expect_refused = [](const std::string& path, const std::string& expected) {
    try {
      ReadGraspFile(path);
      ADD_FAILURE() << path << " was read";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  expect_refused(dir.File("absent.h5"), "cannot read");
  std::ofstream(dir.File("text.h5")) << "not hdf5\n";
  expect_refused(dir.File("text.h5"), "not an HDF5 file");

  // An HDF5 file of another kind, then ours with a wrong version and with broken offsets.
  auto edit = [](const std::string& path, auto&& f) {
    const hid_t h = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(h, 0);
    f(h);
    H5Fclose(h);
  };
  const std::string other = dir.File("other.h5");
  H5Fclose(H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  expect_refused(other, "attribute format is missing");

  const std::string version = dir.File("version.h5");
  WriteGraspFile(version, SampleFile(false));
  edit(version, [](hid_t h) {
    const std::int64_t v = 99;
    const hid_t a = H5Aopen(h, "format_version", H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
  });
  expect_refused(version, "format_version 99");

  const std::string offsets = dir.File("offsets.h5");
  WriteGraspFile(offsets, SampleFile(false));
  edit(offsets, [](hid_t h) {
    const std::int64_t off[4] = {0, 4, 3, 9};  // 3 grasps, 9 contacts: decreasing in the middle
    const hid_t d = H5Dopen2(h, "/grasps/contacts/offset", H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, off);
    H5Dclose(d);
  });
  expect_refused(offsets, "/grasps/contacts/offset: decreasing");

  const std::string rows = dir.File("rows.h5");
  WriteGraspFile(rows, SampleFile(false));
  edit(rows, [](hid_t h) { H5Ldelete(h, "/grasps/quality/epsilon", H5P_DEFAULT); });
  expect_refused(rows, "/grasps/quality/epsilon is missing");
}

}  // namespace
}  // namespace trigrasp::dataset

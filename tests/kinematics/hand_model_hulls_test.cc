// Hard limits of hand loading: a huge collision link or a tiny sample_spacing must load
// in bounded time and memory (found by tests/fuzz hand: a 1 m collision cylinder made LoadHand
// run for minutes), and a link far too large for a hand (a URDF in millimetres) is rejected with
// a message naming the link.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "kinematics/internal/convex_hull.h"

namespace trigrasp::kinematics {
namespace {

std::string TempPath(const std::string& name) {
  const std::string dir = std::string(TRIGRASP_BINARY_DIR) + "/kinematics_hull_limits_tmp";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

// Three one-joint fingers; F3's collision is a cylinder of the given radius and length [m].
std::string WriteHand(const std::string& name, const std::string& f3_cylinder,
                      const std::string& extra_description = "") {
  std::ofstream(TempPath(name + ".urdf")) << R"(<?xml version="1.0"?>
<robot name="toy">
  <link name="palm"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="f1"><collision><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.01 0.01"/></geometry></collision></link>
  <link name="f2"><collision><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.01 0.01"/></geometry></collision></link>
  <link name="f3"><collision><geometry><cylinder )"
                                          << f3_cylinder << R"(/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="palm"/><child link="f1"/>
    <origin xyz="0.05 0.02 0.01"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="palm"/><child link="f2"/>
    <origin xyz="0.05 -0.02 0.01"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="palm"/><child link="f3"/>
    <origin xyz="-0.05 0 0.01"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
)";
  const std::string json = TempPath(name + ".json");
  std::ofstream(json) << R"({"name": "toy", "urdf": ")" << name << R"(.urdf", )"
                      << extra_description << R"(
  "fingers": [
    {"name": "F1", "links": ["f1"], "proximal_joint": "j1",
     "tip_pad": {"link": "f1", "point": [0.06, 0, 0], "normal": [0, 0, -1]},
     "inner_pad": {"link": "f1", "point": [0.03, 0, 0], "normal": [0, 0, -1]}},
    {"name": "F2", "links": ["f2"], "proximal_joint": "j2",
     "tip_pad": {"link": "f2", "point": [0.06, 0, 0], "normal": [0, 0, -1]},
     "inner_pad": {"link": "f2", "point": [0.03, 0, 0], "normal": [0, 0, -1]}},
    {"name": "F3", "links": ["f3"], "proximal_joint": "j3",
     "tip_pad": {"link": "f3", "point": [0, 0, 0], "normal": [1, 0, 0]},
     "inner_pad": {"link": "f3", "point": [0, 0, 0], "normal": [0, 0, 1]}}
  ],
  "palm": {"link": "palm", "point": [0, 0, 0.01], "normal": [0, 0, 1]}
})";
  return json;
}

// Largest signed distance of p outside the hull's facet planes (<= 0 inside, 0 on the surface).
double PlaneExcess(const LinkHull& hull, const Eigen::Vector3d& p) {
  return (hull.planes.topRows<3>().transpose() * p + hull.planes.row(3).transpose()).maxCoeff();
}

TEST(HullLimits, OneMetreCollisionCylinderLoadsWithBoundedSamples) {
  // The fuzzer's input (tests/fuzz/crashes/hand/cylinder_radius_1m_hull_samples.txt): a finger
  // link with a 1.012 m collision cylinder. At the default 6 mm spacing its surface
  // (2 pi r^2 + 2 pi r l = 6.6 m^2) would need ~3.7e5 grid points per m^2, 2.4 million in all.
  const HandModel m = LoadHand(WriteHand("big", R"(radius="1.012" length="0.03")"));
  const LinkHull& hull = m.link(m.LinkIndex("f3")).hull;
  ASSERT_FALSE(hull.empty());
  EXPECT_NEAR(hull.radius, std::hypot(1.012, 0.015), 1e-3);  // polygonised rim: within 1 mm
  EXPECT_LE(hull.samples.cols(), hull.vertices.cols() + internal::kMaxSampleCandidates);
  // Every sample lies on the hull surface (1e-9 m: rounding of barycentric combinations of
  // metre-sized coordinates, ~1e-15 relative).
  for (int i = 0; i < hull.samples.cols(); ++i) {
    EXPECT_NEAR(PlaneExcess(hull, hull.samples.col(i)), 0.0, 1e-9) << "sample " << i;
  }
  // The samples still cover the surface. With the spacing h grown until the candidate count
  // fits the cap, h ~ sqrt(2 A / cap) = sqrt(2 * 6.6 / 5e4) = 1.6 cm; a surface point is within h
  // of a grid point and thinning keeps one sample per 0.7 h cell (diagonal 1.21 h), so within
  // 2.21 h ~ 3.6 cm of a sample. 10 cm allows for the discrete growth steps of h.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int t = static_cast<int>(u(rng) * hull.triangles.cols()) % hull.triangles.cols();
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Eigen::Vector3d p0 = hull.vertices.col(hull.triangles(0, t));
    const Eigen::Vector3d p = p0 + a * (hull.vertices.col(hull.triangles(1, t)) - p0) +
                              b * (hull.vertices.col(hull.triangles(2, t)) - p0);
    worst = std::max(worst, (hull.samples.colwise() - p).colwise().norm().minCoeff());
  }
  EXPECT_LT(worst, 0.10);
}

TEST(HullLimits, TinySampleSpacingIsBounded) {
  // sample_spacing 1 um on a 0.1 x 0.1 x 0.02 m palm box (0.028 m^2) would ask for ~5e10 points.
  const HandModel m =
      LoadHand(WriteHand("fine", R"(radius="0.005" length="0.06")", R"("sample_spacing": 1e-6,)"));
  for (const char* link : {"palm", "f1", "f3"}) {
    const LinkHull& hull = m.link(m.LinkIndex(link)).hull;
    EXPECT_LE(hull.samples.cols(), hull.vertices.cols() + internal::kMaxSampleCandidates) << link;
    // More samples than the default 6 mm spacing would give on these few-cm links (the cap, not
    // a collapse to the hull vertices): at least ten per hull vertex.
    EXPECT_GT(hull.samples.cols(), 10 * hull.vertices.cols()) << link;
  }
}

TEST(HullLimits, MillimetreUrdfIsRejectedNamingTheLink) {
  // The same finger written in millimetres (12 mm radius, 30 mm long read as metres): 24 m.
  const std::string path = WriteHand("mm", R"(radius="12" length="30")");
  try {
    LoadHand(path);
    FAIL() << "a 24 m wide link was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("link f3"), std::string::npos) << what;
    EXPECT_NE(what.find("millimetres"), std::string::npos) << what;
    EXPECT_NE(what.find("mm.urdf"), std::string::npos) << what;
  }
}

TEST(HullLimits, BundledHandsKeepTheRequestedSpacing) {
  // The bundled Barrett hulls need at most 12,792 candidates (bh280 palm), under the cap, so they
  // keep the requested 6 mm spacing: every surface point has a sample within 2.21 h = 13.3 mm
  // (the coverage bound derived in OneMetreCollisionCylinderLoadsWithBoundedSamples).
  for (const char* name : {"bh282", "bh280"}) {
    const HandModel m = LoadHand(name);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0, 1);
    for (const Link& link : m.links()) {
      const LinkHull& hull = link.hull;
      if (hull.empty()) continue;
      double worst = 0;
      for (int trial = 0; trial < 100; ++trial) {
        const int t = static_cast<int>(u(rng) * hull.triangles.cols()) % hull.triangles.cols();
        double a = u(rng), b = u(rng);
        if (a + b > 1) a = 1 - a, b = 1 - b;
        const Eigen::Vector3d p0 = hull.vertices.col(hull.triangles(0, t));
        const Eigen::Vector3d p = p0 + a * (hull.vertices.col(hull.triangles(1, t)) - p0) +
                                  b * (hull.vertices.col(hull.triangles(2, t)) - p0);
        worst = std::max(worst, (hull.samples.colwise() - p).colwise().norm().minCoeff());
      }
      EXPECT_LT(worst, 2.21 * 0.006) << name << " " << link.name;
    }
  }
}

// A hull's collision shape (the FCL convex the self-collision checker queries) is built once:
// links with the same collision geometry (the barrett8 fingers' shared meshes) hold one shape,
// and copies of the model hold the same shapes.
TEST(HullLimits, CollisionShapesAreBuiltOncePerGeometry) {
  const HandModel m = LoadHand("barrett8");
  const HandModel copy = m;
  int links_with_hull = 0;
  std::vector<const internal::LinkShape*> distinct;
  for (int i = 0; i < m.num_links(); ++i) {
    const LinkHull& hull = m.link(i).hull;
    if (hull.empty()) {
      EXPECT_EQ(hull.shape, nullptr) << m.link(i).name;
      continue;
    }
    ++links_with_hull;
    ASSERT_NE(hull.shape, nullptr) << m.link(i).name;
    EXPECT_EQ(copy.link(i).hull.shape, hull.shape) << m.link(i).name;
    bool seen = false;
    for (int j = 0; j < i; ++j) {
      const LinkHull& other = m.link(j).hull;
      if (other.empty() || other.vertices.cols() != hull.vertices.cols()) continue;
      if (other.vertices == hull.vertices && other.triangles == hull.triangles) {
        EXPECT_EQ(other.shape, hull.shape) << m.link(j).name << " and " << m.link(i).name;
        seen = true;
      }
    }
    if (!seen) distinct.push_back(hull.shape.get());
  }
  // The fingers' segments are the same meshes: fewer shapes than links, none built twice.
  EXPECT_LT(static_cast<int>(distinct.size()), links_with_hull);
  std::sort(distinct.begin(), distinct.end());
  EXPECT_EQ(std::unique(distinct.begin(), distinct.end()), distinct.end());
}

}  // namespace
}  // namespace trigrasp::kinematics

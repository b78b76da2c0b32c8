// AnalyzeMesh: the self-intersection check has a work budget. Found by fuzz_mesh_ply,
// a 300-byte PLY with one truncated face of 5005 indices fans into thousands of coincident
// triangles whose bounding boxes all overlap, and the check was quadratic (> 60 s under ASan).
// Ordinary meshes keep their exact count; overlapping piles report "at least N".

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "meshes/internal/geometry.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {
namespace {

// `n` horizontal triangles (planes z = const, each covering the square |x|, |y| < 1) and `n`
// vertical ones (planes x = const, |x| <= 0.8), each with its own three vertices. Every vertical
// triangle's slanted edges pierce every horizontal one inside: n * n crossing pairs. Parallel
// triangles never cross (the test skips coplanar/parallel segments).
TriangleMesh CrossingGrid(int n) {
  TriangleMesh m;
  m.vertices.resize(3, 6 * n);
  m.triangles.resize(3, 2 * n);
  for (int i = 0; i < n; ++i) {
    const double z = -0.9 + 1.8 * i / (n - 1);
    const double x = -0.8 + 1.6 * i / (n - 1);
    m.vertices.col(6 * i + 0) << -1, -1, z;
    m.vertices.col(6 * i + 1) << 3, -1, z;
    m.vertices.col(6 * i + 2) << -1, 3, z;
    m.vertices.col(6 * i + 3) << x, -0.5, -2;
    m.vertices.col(6 * i + 4) << x, 0.5, -2;
    m.vertices.col(6 * i + 5) << x, 0, 2;
    m.triangles.col(2 * i) << 6 * i, 6 * i + 1, 6 * i + 2;
    m.triangles.col(2 * i + 1) << 6 * i + 3, 6 * i + 4, 6 * i + 5;
  }
  return m;
}

TEST(SelfIntersectionBudget, SmallCrossingGridIsCountedExactly) {
  // 12 x 12 = 144 crossing pairs among 24 triangles: far inside the budget (1e6 + 200 * 24).
  const MeshLoadReport r = AnalyzeMesh(CrossingGrid(12));
  EXPECT_TRUE(r.self_intersections_complete);
  EXPECT_EQ(r.self_intersections, 144);
  EXPECT_FALSE(r.watertight);
  bool found = false;
  for (const auto& w : r.warnings) found |= w == "144 self-intersecting triangle pairs";
  EXPECT_TRUE(found);
}

TEST(SelfIntersectionBudget, HugePileOfOverlappingTrianglesStopsAndSaysAtLeast) {
  // 1500 x 1500 crossing pairs among 3000 triangles. Every crossing pair is one triangle-pair
  // test, so the full check needs work >= 2.25e6, more than the budget 1e6 + 200 * 3000 = 1.6e6:
  // the check stops with a lower bound.
  const TriangleMesh m = CrossingGrid(1500);
  const long long budget = internal::SelfIntersectionWorkBudget(3000);
  EXPECT_EQ(budget, 1600000);
  const internal::SelfIntersectionCount full = internal::CountSelfIntersections(m, 1LL << 60);
  EXPECT_TRUE(full.complete);
  EXPECT_EQ(full.count, 1500 * 1500);
  EXPECT_GE(full.work, 1500 * 1500);

  const MeshLoadReport r = AnalyzeMesh(m);
  EXPECT_FALSE(r.self_intersections_complete);
  EXPECT_LT(r.self_intersections, 1500 * 1500);
  EXPECT_FALSE(r.watertight);
  const std::string prefix = "at least " + std::to_string(r.self_intersections) +
                             " self-intersecting triangle pairs (check stopped after ";
  bool found = false;
  for (const auto& w : r.warnings) found |= w.rfind(prefix, 0) == 0;
  EXPECT_TRUE(found) << prefix;
  // The budget is checked before each node pair and each row of a leaf pair, so it is overrun by
  // at most one row (fewer pairs than the 3000 triangles).
  const internal::SelfIntersectionCount capped = internal::CountSelfIntersections(m, budget);
  EXPECT_FALSE(capped.complete);
  EXPECT_EQ(capped.count, r.self_intersections);
  EXPECT_GE(capped.work, budget);
  EXPECT_LT(capped.work, budget + 3000);
}

TEST(SelfIntersectionBudget, ThreadsGiveTheSingleThreadedCountAndWork) {
  // 300 x 300 crossing pairs among 600 triangles. Every pair is visited once in any order, so a
  // check under its budget has the same count and work on any number of threads; a capped one is
  // redone in order, so its lower bound is the single-threaded one too.
  const TriangleMesh m = CrossingGrid(300);
  const internal::SelfIntersectionCount one = internal::CountSelfIntersections(m, 1LL << 60, 1);
  ASSERT_TRUE(one.complete);
  EXPECT_EQ(one.count, 300 * 300);
  const internal::SelfIntersectionCount capped_one = internal::CountSelfIntersections(m, 20000, 1);
  ASSERT_FALSE(capped_one.complete);
  for (const int threads : {2, 3, 8}) {
    SCOPED_TRACE(threads);
    const internal::SelfIntersectionCount r =
        internal::CountSelfIntersections(m, 1LL << 60, threads);
    EXPECT_TRUE(r.complete);
    EXPECT_EQ(r.count, one.count);
    EXPECT_EQ(r.work, one.work);
    const internal::SelfIntersectionCount c = internal::CountSelfIntersections(m, 20000, threads);
    EXPECT_FALSE(c.complete);
    EXPECT_EQ(c.count, capped_one.count);
    EXPECT_EQ(c.work, capped_one.work);
  }
}

TEST(SelfIntersectionBudget, PlyWithOneFaceOfFiveThousandIndicesLoadsAndSaysAtLeast) {
  // The shape of the fuzz finding (tests/fuzz/crashes/mesh_ply/face_with_5005_indices_*.ply, now
  // rejected earlier as truncated), as a valid file: one polygon of 5000 indices cycling over the
  // corners of a 5 cm square fans into 4998 triangles (0, i, i+1) over the same square, whose
  // boxes all overlap: ~1.25e7 triangle pairs, beyond the budget 1e6 + 200 * 4998.
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list ushort int vertex_indices\n"
         "end_header\n0 0 0\n0.05 0 0\n0.05 0.05 0\n0 0.05 0\n5000";
  for (int i = 0; i < 5000; ++i) ply << ' ' << i % 4;
  ply << '\n';
  const std::string path = ::testing::TempDir() + "/trigrasp_fan_5000.ply";
  std::ofstream(path) << ply.str();
  MeshLoadOptions options;
  options.scale = 1;  // flat 5 cm square: skip the unit check, which is not under test
  MeshLoadReport r;
  LoadMesh(path, options, &r);
  EXPECT_FALSE(r.self_intersections_complete);
  EXPECT_FALSE(r.watertight);
  bool found = false;
  for (const auto& w : r.warnings) found |= w.rfind("at least ", 0) == 0;
  EXPECT_TRUE(found);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace trigrasp::meshes

// The object as the physics replay sees it: collision shapes and inertia.

#include "physics/physics_object.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "meshes/object_model.h"

namespace trigrasp::physics {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (name + "." + std::to_string(::testing::UnitTest::GetInstance()->random_seed())))
      .string();
}

TEST(ReadConvexPiecesTest, SplitsGroupsAndReindexes) {
  // Two tetrahedra in one OBJ; the second group uses a quad, a negative (relative) index and
  // the "v/vt/vn" index form.
  const std::string path = TempPath("pieces.obj");
  {
    std::ofstream f(path);
    f << "o convex_0\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
         "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
         "o convex_1\nv 2 0 0\nv 3 0 0\nv 2 1 0\nv 2 0 1\nv 3 1 0\n"
         "f 5/1/1 7 6\nf 5 6 8\nf 5 8 7\nf 6 9 7 8\nf 6 -2 9\n";
  }
  const std::vector<meshes::TriangleMesh> pieces = ReadConvexPieces(path);
  std::remove(path.c_str());
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0].num_vertices(), 4);
  EXPECT_EQ(pieces[0].num_triangles(), 4);
  EXPECT_EQ(pieces[1].num_vertices(), 5);
  EXPECT_EQ(pieces[1].num_triangles(), 6);                   // 3 triangles + quad (2) + 1
  EXPECT_TRUE(pieces[1].vertices.row(0).minCoeff() >= 2.0);  // only its own vertices
  // Unit right tetrahedron: volume 1/6 (outward faces as written).
  EXPECT_NEAR(meshes::ComputeMassProperties(pieces[0], true).volume, 1.0 / 6, 1e-12);
}

TEST(ReadConvexPiecesTest, BadIndexNamesTheFile) {
  const std::string path = TempPath("bad_pieces.obj");
  {
    std::ofstream f(path);
    f << "o convex_0\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n";
  }
  try {
    ReadConvexPieces(path);
    FAIL() << "accepted an index out of range";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  EXPECT_THROW(ReadConvexPieces(path), std::invalid_argument);  // now missing
}

TEST(PhysicsObjectTest, BoxIsAPrimitiveWithAnalyticInertia) {
  const PhysicsObject box = LoadPhysicsObject("box:0.06,0.04,0.2");
  ASSERT_EQ(box.shapes.size(), 1u);
  EXPECT_EQ(box.shapes[0].kind, ObjectShape::Kind::kBox);
  EXPECT_EQ(box.collision_source, "primitive");
  EXPECT_EQ(box.inertia_source, "mesh_volume");
  // Solid box per kg: Ixx = (b^2 + c^2) / 12. The tessellation of a box is exact, so only
  // floating-point round-off remains (1e-12 relative).
  const Eigen::Vector3d e(0.06, 0.04, 0.2);
  const Eigen::Vector3d expected((e.y() * e.y() + e.z() * e.z()) / 12,
                                 (e.x() * e.x() + e.z() * e.z()) / 12,
                                 (e.x() * e.x() + e.y() * e.y()) / 12);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(box.inertia_per_kg(k, k), expected(k), 1e-12 * expected.maxCoeff());
  }
  EXPECT_NEAR(box.inertia_per_kg(0, 1), 0, 1e-12 * expected.maxCoeff());
}

TEST(PhysicsObjectTest, ConeBecomesAConvexHullOfItsTessellation) {
  const PhysicsObject cone = LoadPhysicsObject("cone:0.04,0.01,0.15");
  ASSERT_EQ(cone.shapes.size(), 1u);
  EXPECT_EQ(cone.shapes[0].kind, ObjectShape::Kind::kConvex);
  EXPECT_GE(cone.shapes[0].vertices.cols(), 8);
}

TEST(PhysicsObjectTest, YcbScanUsesItsConvexPieces) {
  // The V-HACD file of the mustard bottle has 4 pieces (`o convex_0..3`), none flat.
  const std::string source =
      std::string(TRIGRASP_SOURCE_DIR) + "/meshes/data/ycb/006_mustard_bottle.obj";
  const PhysicsObject bottle = LoadPhysicsObject(source);
  EXPECT_NE(bottle.collision_source.find("convex_pieces:"), std::string::npos);
  EXPECT_NE(bottle.collision_source.find("ycb_convex/006_mustard_bottle.obj"), std::string::npos);
  EXPECT_EQ(bottle.shapes.size(), 4u);
  // Inertia positive definite, centre of mass inside the bounds.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(bottle.inertia_per_kg);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0);
  const meshes::ObjectModel model = meshes::LoadObject(source);
  EXPECT_TRUE(model.bounds().contains(bottle.com_O));
}

TEST(PhysicsObjectTest, CupGetsOneHullPerShell) {
  // The procedural cup is two closed shells (body, handle): two convex hulls.
  const PhysicsObject cup = LoadPhysicsObject("cup");
  EXPECT_EQ(cup.collision_source, "shell_hulls");
  EXPECT_EQ(cup.shapes.size(), 2u);
}

}  // namespace
}  // namespace trigrasp::physics

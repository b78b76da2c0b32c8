// FCL collision model: convex shape vs object distances, witnesses and penetration.
#include "meshes/collision.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trigrasp::meshes {
namespace {

// A 2 cm cube (hull of its corners) as the hand-link shape.
ConvexShape Cube(double half = 0.01) {
  Eigen::Matrix3Xd pts(3, 8);
  for (int i = 0; i < 8; ++i) {
    pts.col(i) = Eigen::Vector3d(i & 1 ? half : -half, i & 2 ? half : -half, i & 4 ? half : -half);
  }
  return ConvexShape::FromPoints(pts);
}

Eigen::Isometry3d At(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

TEST(ConvexShapeTest, HullOfPoints) {
  const ConvexShape cube = Cube();
  EXPECT_EQ(cube.vertices().cols(), 8);
  EXPECT_EQ(cube.mesh().num_triangles(), 12);
  EXPECT_NEAR(ComputeMassProperties(cube.mesh(), true).volume, 8e-6, 1e-18);
  Eigen::Matrix3Xd flat(3, 4);
  flat << 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0;
  EXPECT_THROW(ConvexShape::FromPoints(flat), std::invalid_argument);
}

TEST(ObjectCollisionModelTest, SeparatedDistanceAgainstASphere) {
  // Analytic: the cube's face at x = 0.09 is nearest the sphere (r = 0.05): distance 0.04.
  for (const ObjectModel& object :
       {ObjectModel::FromPrimitive(Primitive{Sphere{0.05}}, "sphere"),
        ObjectModel::FromMesh(Tessellate(Primitive{Sphere{0.05}}, 64), "mesh")}) {
    const ObjectCollisionModel model(object);
    const DistanceResult d = model.Distance(Cube(), At(Eigen::Vector3d(0.1, 0, 0)));
    EXPECT_FALSE(d.collision);
    // GJK converges to ~1e-6 m; the 64-gon facets lie up to 1.2e-4 m inside the sphere.
    const double tol = object.analytic() ? 1e-6 : 1.3e-4;
    EXPECT_NEAR(d.distance, 0.04, tol);
    EXPECT_NEAR(d.p_OA.x(), 0.09, tol);
    EXPECT_NEAR(d.p_OB.norm(), 0.05, tol);
    EXPECT_FALSE(model.Collide(Cube(), At(Eigen::Vector3d(0.1, 0, 0))));
  }
}

TEST(ObjectCollisionModelTest, PenetrationFromTheObjectSignedDistance) {
  const ObjectCollisionModel model(ObjectModel::FromPrimitive(Primitive{Sphere{0.05}}, "sphere"));
  // Cube centred at x = 0.05: its corners (0.04, +-0.01, +-0.01) are inside, at distance
  // sqrt(0.04^2 + 2 * 0.01^2) = 0.042426 from the centre: depth 0.05 - 0.042426.
  const DistanceResult d = model.Distance(Cube(), At(Eigen::Vector3d(0.05, 0, 0)));
  EXPECT_TRUE(d.collision);
  EXPECT_TRUE(model.Collide(Cube(), At(Eigen::Vector3d(0.05, 0, 0))));
  EXPECT_NEAR(d.distance, std::sqrt(0.04 * 0.04 + 2e-4) - 0.05, 1e-15);
  EXPECT_NEAR(d.p_OA.x(), 0.04, 1e-15);
  EXPECT_NEAR(d.p_OB.norm(), 0.05, 1e-15);
  DistanceRequest no_depth;
  no_depth.enable_penetration = false;
  EXPECT_EQ(model.Distance(Cube(), At(Eigen::Vector3d(0.05, 0, 0)), no_depth).distance, 0);
}

TEST(ObjectCollisionModelTest, MeshObjectFromAScan) {
  const ObjectModel apple = LoadObject("013_apple");
  const ObjectCollisionModel model(apple);
  const Eigen::Vector3d c = apple.center();
  // Far along +x: the distance equals the cube's x-gap to the mesh's max x (the nearest point
  // need not be at max x, so it is at most that gap).
  const DistanceResult far = model.Distance(Cube(), At(c + Eigen::Vector3d(0.2, 0, 0)));
  EXPECT_FALSE(far.collision);
  EXPECT_GT(far.distance, 0);
  EXPECT_LE(far.distance, c.x() + 0.19 - apple.bounds().max().x() + 1e-9);
  // The witness on the object is on its surface (independent distance field).
  EXPECT_LT(std::abs(apple.SignedDistance(far.p_OB).distance), 1e-6);
  // At the centre the cube is inside: deepest corner depth ~ from the signed distance.
  const DistanceResult in = model.Distance(Cube(), At(c));
  EXPECT_TRUE(in.collision);
  EXPECT_LT(in.distance, -0.01);
}

}  // namespace
}  // namespace trigrasp::meshes

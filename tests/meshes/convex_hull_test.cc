// Convex hulls (Qhull): closed outward meshes whose planes bound every input point.
#include "meshes/convex_hull.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <stdexcept>
#include <string>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {
namespace {

// Every triangle lies on its plane (unit outward normal, counter-clockwise seen from outside),
// every input point is inside or on every plane, and the mesh is closed and consistently oriented.
void ExpectValidHull(const ConvexHull& hull, const Eigen::Matrix3Xd& points) {
  const TriangleMesh& m = hull.mesh;
  ASSERT_EQ(hull.planes.cols(), m.num_triangles());
  for (int t = 0; t < m.num_triangles(); ++t) {
    const Eigen::Vector3d n = hull.planes.col(t).head<3>();
    const double d = hull.planes(3, t);
    EXPECT_NEAR(n.norm(), 1, 1e-12);
    const Eigen::Vector3d a = m.vertices.col(m.triangles(0, t)),
                          b = m.vertices.col(m.triangles(1, t)),
                          c = m.vertices.col(m.triangles(2, t));
    for (const Eigen::Vector3d& p : {a, b, c}) EXPECT_NEAR(n.dot(p) + d, 0, 1e-12);
    EXPECT_GT((b - a).cross(c - a).dot(n), 0);
  }
  // Qhull's facets are exact to its round-off (~1e-15 here): a 1e-12 margin.
  for (int i = 0; i < points.cols(); ++i) {
    EXPECT_LE(
        (hull.planes.topRows<3>().transpose() * points.col(i) + hull.planes.row(3).transpose())
            .maxCoeff(),
        1e-12);
  }
  const MeshLoadReport report = AnalyzeMesh(m);
  EXPECT_TRUE(report.closed);
  EXPECT_EQ(report.shells, 1);
  // Euler: V - E + F = 2 with E = 3F/2 for a closed triangulated sphere.
  EXPECT_EQ(2 * m.num_vertices() - m.num_triangles(), 4);
}

TEST(ConvexHullTest, CubeWithInteriorPointsIsTheCube) {
  Eigen::Matrix3Xd points(3, 8 + 20);
  for (int i = 0; i < 8; ++i) {
    points.col(i) = Eigen::Vector3d(i & 1 ? 0.1 : 0, i & 2 ? 0.1 : 0, i & 4 ? 0.1 : 0);
  }
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.01, 0.09);
  for (int i = 8; i < points.cols(); ++i) points.col(i) = Eigen::Vector3d(u(rng), u(rng), u(rng));
  const ConvexHull hull = ComputeConvexHull(points, "cube");
  EXPECT_EQ(hull.mesh.num_vertices(), 8);
  EXPECT_EQ(hull.mesh.num_triangles(), 12);
  ExpectValidHull(hull, points);
  // The hull of the corners is the cube: volume 1e-3 m^3 up to round-off.
  EXPECT_NEAR(ComputeMassProperties(hull.mesh, true).volume, 1e-3, 1e-17);
}

TEST(ConvexHullTest, RandomBallPointsAreDeterministic) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0, 1);
  Eigen::Matrix3Xd points(3, 500);
  for (int i = 0; i < points.cols(); ++i) points.col(i) = Eigen::Vector3d(n(rng), n(rng), n(rng));
  const ConvexHull a = ComputeConvexHull(points, "ball");
  ExpectValidHull(a, points);
  const ConvexHull b = ComputeConvexHull(points, "ball");
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.planes, b.planes);
}

TEST(ConvexHullTest, TooFewOrFlatPointsNameTheCaller) {
  try {
    ComputeConvexHull(Eigen::Matrix3Xd::Random(3, 3), "three points");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("three points: convex hull needs at least 4 points"),
              std::string::npos)
        << e.what();
  }
  Eigen::Matrix3Xd flat = Eigen::Matrix3Xd::Random(3, 10);
  flat.row(2).setZero();
  try {
    ComputeConvexHull(flat, "flat points");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("flat points: convex hull failed", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;  // one line
  }
}

}  // namespace
}  // namespace trigrasp::meshes

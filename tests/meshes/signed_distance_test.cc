// Mesh signed distance: BVH vs brute force, sign vs ray parity, sphere vs analytic; vertices
// inside a convex polytope: tree vs brute force, and a box corner in closed form.
#include "meshes/signed_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "math/planes.h"
#include "meshes/convex_hull.h"
#include "meshes/internal/geometry.h"
#include "meshes/primitives.h"
#include "meshes/ray_cast.h"
#include "tests/meshes/test_util.h"

namespace trigrasp::meshes {
namespace {

TEST(ClosestPointOnTriangleTest, NoSampledPointIsCloser) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a(n(rng), n(rng), n(rng)), b(n(rng), n(rng), n(rng)),
        c(n(rng), n(rng), n(rng));
    const Eigen::Vector3d p = 2 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    internal::TriangleFeature f;
    const Eigen::Vector3d q = internal::ClosestPointOnTriangle(p, a, b, c, &f);
    const double d = (p - q).norm();
    for (int i = 0; i < 200; ++i) {
      double s = u(rng), t = u(rng);
      if (s + t > 1) {
        s = 1 - s;
        t = 1 - t;
      }
      EXPECT_GE((p - (a + s * (b - a) + t * (c - a))).norm(), d - 1e-12);
    }
  }
}

TEST(MeshDistanceFieldTest, BvhEqualsBruteForceOnAYcbScan) {
  const TriangleMesh mesh = LoadMesh(testing::YcbPath("025_mug"));
  const MeshDistanceField field(mesh);
  const Eigen::AlignedBox3d box = MeshBounds(mesh);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p = box.min() - 0.02 * Eigen::Vector3d::Ones() +
                              (box.sizes() + 0.04 * Eigen::Vector3d::Ones())
                                  .cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < mesh.num_triangles(); ++t) {
      internal::TriangleFeature f;
      const Eigen::Vector3d q = internal::ClosestPointOnTriangle(
          p, mesh.vertices.col(mesh.triangles(0, t)), mesh.vertices.col(mesh.triangles(1, t)),
          mesh.vertices.col(mesh.triangles(2, t)), &f);
      best = std::min(best, (p - q).norm());
    }
    const SignedDistanceResult r = field.SignedDistance(p);
    EXPECT_NEAR(std::abs(r.distance), best, 1e-15);  // same closest triangle: exact
    EXPECT_NEAR(field.UnsignedDistance(p), best, 1e-15);
    EXPECT_LT((p - r.distance * r.gradient - r.closest_point).norm(), 1e-12);
  }
}

// Planes [n; -n.p0] (unit outward n) of a closed, outward-oriented triangle mesh.
Eigen::Matrix4Xd FacePlanes(const TriangleMesh& hull) {
  Eigen::Matrix4Xd planes(4, hull.num_triangles());
  for (int t = 0; t < hull.num_triangles(); ++t) {
    const Eigen::Vector3d a = hull.vertices.col(hull.triangles(0, t)),
                          b = hull.vertices.col(hull.triangles(1, t)),
                          c = hull.vertices.col(hull.triangles(2, t));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    planes.col(t) << n, -n.dot(a);
  }
  return planes;
}

// Vertices near a convex polytope: the tree query returns exactly the (value, vertex) pairs of a
// brute-force scan with the same ball and plane-value tests (with a count, its first ones), for
// random hulls of random poses, thresholds below, at and above zero (inside, touching, near), and
// balls that cut the set.
TEST(MeshDistanceFieldTest, VerticesNearPolytopeEqualsBruteForce) {
  const TriangleMesh mesh = LoadMesh(testing::YcbPath("025_mug"));
  const MeshDistanceField field(mesh);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int found = 0, cut_by_ball = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Isometry3d X_OS = testing::RandomPose(rng);
    const Eigen::Vector3d centre_O =
        mesh.vertices.col(std::uniform_int_distribution<int>(0, mesh.num_vertices() - 1)(rng));
    Eigen::Matrix3Xd points_S(3, 40);
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector3d unit = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      points_S.col(k) = X_OS.inverse() * centre_O + 0.02 * std::cbrt(u01(rng)) * unit;
    }
    const Eigen::Matrix4Xd planes_S = FacePlanes(ComputeConvexHull(points_S, "test hull").mesh);
    const Eigen::Isometry3d X_SO = X_OS.inverse();
    const double below = 0.004 * (trial % 3) - 0.002;  // -2, 2 and 6 mm
    const double radius = trial % 4 == 3 ? 0.01 : 0.03;
    std::vector<std::pair<double, int>> brute;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const Eigen::Vector3d p = mesh.vertices.col(v);
      if ((p - centre_O).squaredNorm() > radius * radius) continue;
      const double value = math::MaxPlaneValue(planes_S, X_SO * p);
      if (value < below) brute.emplace_back(value, v);
    }
    std::vector<std::pair<double, int>> tree;
    field.VerticesNearPolytope(planes_S, X_SO, centre_O, radius, below, &tree);
    std::sort(tree.begin(), tree.end());
    std::sort(brute.begin(), brute.end());
    EXPECT_EQ(tree, brute) << "trial " << trial;
    // The k smallest only: the first k of the sorted list, appended after what *out held.
    for (const int k : {1, 3, 50}) {
      std::vector<std::pair<double, int>> best = {{-1.0, -1}};
      field.VerticesNearPolytope(planes_S, X_SO, centre_O, radius, below, &best, k);
      std::vector<std::pair<double, int>> expected = {{-1.0, -1}};
      expected.insert(expected.end(), brute.begin(),
                      brute.begin() + std::min<std::ptrdiff_t>(k, brute.size()));
      EXPECT_EQ(best, expected) << "trial " << trial << " k " << k;
    }
    found += static_cast<int>(brute.size());
    if (trial % 4 == 3) cut_by_ball += static_cast<int>(brute.size());
  }
  EXPECT_GT(found, 100);
  EXPECT_GT(cut_by_ball, 0);
}

// Random hulls (30 or 300 points in a 2.5 cm ball around a random scan vertex; the larger ones
// have hundreds of faces, as link hulls do, far more than the search prunes boxes with) at random
// poses against the mug, whose rim and handle are the thin features this query exists for: the
// tree search returns exactly the brute-force maximum over every vertex of the minimum over the
// planes (same arithmetic, so equal to the last bit), and min_depth only hides shallower answers.
TEST(MeshDistanceFieldTest, DeepestVertexInsideEqualsBruteForce) {
  const TriangleMesh mesh = LoadMesh(testing::YcbPath("025_mug"));
  const MeshDistanceField field(mesh);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<bool> used(mesh.num_vertices(), false);  // the query sees vertices of triangles
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) used[mesh.triangles(k, t)] = true;
  }
  int inside = 0;
  const int trials = 60;
  for (int trial = 0; trial < trials; ++trial) {
    const int num_points = trial % 2 == 0 ? 30 : 300;
    const Eigen::Isometry3d X_OS = testing::RandomPose(rng);
    const Eigen::Vector3d centre_O =
        mesh.vertices.col(std::uniform_int_distribution<int>(0, mesh.num_vertices() - 1)(rng));
    Eigen::Matrix3Xd points_S(3, num_points);
    for (int k = 0; k < num_points; ++k) {  // uniform in the ball
      const Eigen::Vector3d unit = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      points_S.col(k) = X_OS.inverse() * centre_O + 0.025 * std::cbrt(u01(rng)) * unit;
    }
    const TriangleMesh hull = ComputeConvexHull(points_S, "test hull").mesh;
    const Eigen::Matrix4Xd planes_S = FacePlanes(hull);
    Eigen::AlignedBox3d bounds_O;
    for (int v = 0; v < hull.num_vertices(); ++v) bounds_O.extend(X_OS * hull.vertices.col(v));
    const Eigen::Isometry3d X_SO = X_OS.inverse();

    double brute = 0;
    int brute_vertex = -1;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if (!used[v]) continue;
      const Eigen::Vector3d p_S = X_SO * mesh.vertices.col(v);
      double depth = std::numeric_limits<double>::infinity();
      for (int f = 0; f < planes_S.cols(); ++f) {
        depth = std::min(depth, -(planes_S.col(f).head<3>().dot(p_S) + planes_S(3, f)));
      }
      if (depth > brute) brute = depth, brute_vertex = v;
    }
    const auto r = field.DeepestVertexInside(planes_S, X_SO, bounds_O);
    EXPECT_EQ(r.depth, brute) << "trial " << trial;
    EXPECT_EQ(r.vertex, brute_vertex) << "trial " << trial;
    if (brute_vertex < 0) continue;
    ++inside;
    EXPECT_EQ(r.p_O, mesh.vertices.col(brute_vertex));
    const Eigen::Vector3d p_S = X_SO * r.p_O;
    EXPECT_NEAR(-(planes_S.col(r.plane).head<3>().dot(p_S) + planes_S(3, r.plane)), r.depth, 1e-15);
    EXPECT_EQ(field.DeepestVertexInside(planes_S, X_SO, bounds_O, 0.5 * brute).depth, brute);
    const auto none = field.DeepestVertexInside(planes_S, X_SO, bounds_O, brute);
    EXPECT_EQ(none.vertex, -1);
    EXPECT_EQ(none.depth, 0);
  }
  EXPECT_GE(inside, trials / 3);  // the hulls straddle the surface: most contain vertices
}

// A box's corner inside an axis-aligned cube: its depth is its distance to the cube's nearest
// face, min over the axes of (0.05 - 0.04, 0.07 - 0.05) = 0.01; no other vertex of the box lies
// deeper (a point of the box inside the cube is within 0.01 of its corner in every coordinate).
TEST(MeshDistanceFieldTest, BoxCornerDepthInsideACube) {
  const TriangleMesh box =
      Tessellate(Primitive{Box{Eigen::Vector3d(0.1, 0.1, 0.1)}, Eigen::Isometry3d::Identity()});
  const MeshDistanceField field(box);
  Eigen::Matrix4Xd planes(4, 6);
  for (int a = 0; a < 3; ++a) {
    planes.col(2 * a) << Eigen::Vector3d::Unit(a), -0.07;      // x_a <= 0.07
    planes.col(2 * a + 1) << -Eigen::Vector3d::Unit(a), 0.04;  // x_a >= 0.04
  }
  const Eigen::AlignedBox3d cube(Eigen::Vector3d::Constant(0.04), Eigen::Vector3d::Constant(0.07));
  const auto r = field.DeepestVertexInside(planes, Eigen::Isometry3d::Identity(), cube);
  EXPECT_NEAR(r.depth, 0.01, 1e-15);
  EXPECT_EQ(r.p_O, Eigen::Vector3d::Constant(0.05));
  EXPECT_EQ(r.plane % 2, 1);  // a lower face (x_a >= 0.04) is the nearest
  // Moved off the box, no vertex is inside.
  Eigen::Isometry3d X_SO = Eigen::Isometry3d::Identity();
  X_SO.translation() = Eigen::Vector3d(-0.011, 0, 0);
  const Eigen::Vector3d shift(0.011, 0, 0);
  const Eigen::AlignedBox3d moved(cube.min() + shift, cube.max() + shift);
  EXPECT_EQ(field.DeepestVertexInside(planes, X_SO, moved).vertex, -1);
  // Moved the other way, the corner is at x = 0.061 in the cube: depth min(0.021, 0.009, 0.01).
  EXPECT_NEAR(field.DeepestVertexInside(planes, X_SO.inverse(), cube).depth, 0.009, 1e-15);
}

// Inside/outside by counting crossings of a ray (odd = inside), with Embree, for a watertight
// scan: the pseudo-normal sign must agree away from the surface.
TEST(MeshDistanceFieldTest, SignAgreesWithRayParity) {
  const TriangleMesh mesh = LoadMesh(testing::YcbPath("013_apple"));
  const MeshDistanceField field(mesh);
  const MeshRayCaster caster(mesh);
  const Eigen::AlignedBox3d box = MeshBounds(mesh);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int inside = 0, checked = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d p =
        box.min() + box.sizes().cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const SignedDistanceResult r = field.SignedDistance(p);
    if (std::abs(r.distance) < 1e-4) continue;  // parity is ill-conditioned at the surface
    const Eigen::Vector3d dir = Eigen::Vector3d(0.3, 0.5, 0.81).normalized();
    int crossings = 0;
    Eigen::Vector3d o = p;
    while (auto h = caster.CastRay(o, dir)) {
      ++crossings;
      o = h->p_OH + 1e-7 * dir;
      ASSERT_LT(crossings, 100);
    }
    EXPECT_EQ(crossings % 2 == 1, r.distance < 0) << p.transpose();
    inside += r.distance < 0;
    ++checked;
  }
  EXPECT_GT(inside, 50);  // the test saw both sides
  EXPECT_GT(checked - inside, 50);
}

TEST(MeshDistanceFieldTest, TessellatedSphereWithinChordError) {
  constexpr int kN = 128;
  const double r = 0.04;
  Primitive s;
  s.shape = Sphere{r};
  const MeshDistanceField field(Tessellate(s, kN));
  // Facets lie within r (1 - cos(sqrt(2) pi / n)) of the sphere (4.8e-5 m here).
  const double chord = r * (1 - std::cos(std::sqrt(2.0) * M_PI / kN));
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 0.03);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(n(rng), n(rng), n(rng));
    const SignedDistanceResult d = field.SignedDistance(p);
    EXPECT_NEAR(d.distance, p.norm() - r, chord);
    if (std::abs(p.norm() - r) > chord) {
      EXPECT_EQ(d.distance < 0, p.norm() < r);
    }
    EXPECT_NEAR(d.gradient.norm(), 1, 1e-12);
  }
  // On the surface (a vertex): distance 0, gradient = the angle-weighted pseudo-normal, which
  // by symmetry of the ring is within the facet angle of the radial direction.
  const Eigen::Vector3d v = Tessellate(s, kN).vertices.col(5);
  const SignedDistanceResult d = field.SignedDistance(v);
  EXPECT_NEAR(d.distance, 0, 1e-15);
  EXPECT_GT(d.gradient.dot(v.normalized()), std::cos(std::sqrt(2.0) * M_PI / kN));
}

}  // namespace
}  // namespace trigrasp::meshes

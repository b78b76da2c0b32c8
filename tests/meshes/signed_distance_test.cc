// Mesh signed distance: BVH vs brute force, sign vs ray parity, sphere vs analytic.
#include "meshes/signed_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

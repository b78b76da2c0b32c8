// Primitive specs, volumes/areas/bounds vs tessellations, exact rays and signed distances.
#include "meshes/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "meshes/ray_cast.h"
#include "meshes/signed_distance.h"
#include "tests/meshes/test_util.h"

namespace trigrasp::meshes {
namespace {

Primitive Make(const Shape& s, const Eigen::Isometry3d& X = Eigen::Isometry3d::Identity()) {
  Primitive p;
  p.shape = s;
  p.X_OP = X;
  return p;
}

std::string ParseError(const std::string& spec) {
  try {
    ParsePrimitiveSpec(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PrimitiveSpecTest, ParsesEveryClass) {
  const Primitive b = ParsePrimitiveSpec("box:0.06, 0.04 ,0.2");
  ASSERT_TRUE(std::holds_alternative<Box>(b.shape));
  EXPECT_EQ(std::get<Box>(b.shape).size, Eigen::Vector3d(0.06, 0.04, 0.2));
  EXPECT_TRUE(b.X_OP.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(std::get<Sphere>(ParsePrimitiveSpec("sphere:0.035").shape).radius, 0.035);
  const auto c = std::get<Cylinder>(ParsePrimitiveSpec("cylinder:0.03,0.12").shape);
  EXPECT_EQ(c.radius, 0.03);
  EXPECT_EQ(c.height, 0.12);
  const auto k = std::get<Cone>(ParsePrimitiveSpec("cone:0.04,0.01,0.15").shape);
  EXPECT_EQ(k.bottom_radius, 0.04);
  EXPECT_EQ(k.top_radius, 0.01);
  EXPECT_EQ(k.height, 0.15);
  EXPECT_NO_THROW(ParsePrimitiveSpec("cone:0.04,0,0.15"));  // a true cone (apex on top)
  // PrimitiveSpec writes 17 digits: the round trip is exact.
  for (const char* s :
       {"box:0.06,0.04,0.2", "sphere:0.035", "cylinder:0.03,0.12", "cone:0.04,0.01,0.15"}) {
    const Primitive p = ParsePrimitiveSpec(s);
    EXPECT_EQ(PrimitiveSpec(ParsePrimitiveSpec(PrimitiveSpec(p.shape)).shape),
              PrimitiveSpec(p.shape));
    EXPECT_EQ(PrimitiveName(p.shape), std::string(s).substr(0, std::string(s).find(':')));
  }
  EXPECT_TRUE(LooksLikePrimitiveSpec("box:1"));
  EXPECT_FALSE(LooksLikePrimitiveSpec("meshes/box.obj"));
  EXPECT_FALSE(LooksLikePrimitiveSpec("cup"));
}

TEST(PrimitiveSpecTest, BadSpecsNameTheProblem) {
  EXPECT_NE(ParseError("box:0.06,abc").find("'abc' is not a number"), std::string::npos);
  EXPECT_NE(ParseError("box:0.06,abc").find("box:0.06,abc"), std::string::npos);
  EXPECT_NE(ParseError("box:0.06,0.04").find("got 2 numbers"), std::string::npos);
  EXPECT_NE(ParseError("box:0.06,0.04,0.2,").find("empty"), std::string::npos);
  EXPECT_NE(ParseError("box:").find("got 0 numbers"), std::string::npos);
  EXPECT_NE(ParseError("sphere:-1").find("sphere radius"), std::string::npos);
  EXPECT_NE(ParseError("cylinder:0.03,nan").find("cylinder height"), std::string::npos);
  EXPECT_NE(ParseError("cylinder:0.03,0").find("cylinder height"), std::string::npos);
  EXPECT_NE(ParseError("cone:0,0,0.1").find("both be 0"), std::string::npos);
  EXPECT_NE(ParseError("cone:0.1,-0.1,0.1").find("top_radius"), std::string::npos);
  EXPECT_NE(ParseError("box:0,1,1").find("box size x"), std::string::npos);
  EXPECT_NE(ParseError("torus:0.1,0.02").find("unknown primitive 'torus'"), std::string::npos);
  EXPECT_NE(ParseError("sphere").find("expected NAME:NUMBERS"), std::string::npos);
}

TEST(PrimitiveTest, VolumeAreaCircumradiusAgainstTessellation) {
  constexpr int kN = 64;
  // Regular inscribed n-gon cross-sections: area = (n/2) r^2 sin(2 pi/n) exactly, so the
  // tessellated cylinder/frustum volumes are known in closed form.
  const double polygon = 0.5 * kN * std::sin(2 * M_PI / kN) / M_PI;  // area ratio to the circle
  struct Case {
    Shape shape;
    double volume_ratio;  // tessellation volume / exact volume
  };
  const Case cases[] = {{Box{Eigen::Vector3d(0.1, 0.2, 0.3)}, 1.0},
                        {Cylinder{0.03, 0.12}, polygon},
                        {Cone{0.04, 0.01, 0.15}, polygon},
                        {Cone{0.0, 0.03, 0.1}, polygon}};
  for (const auto& c : cases) {
    const TriangleMesh m = Tessellate(Make(c.shape), kN);
    const MeshMassProperties mp = ComputeMassProperties(m, true);
    EXPECT_NEAR(mp.volume, Volume(c.shape) * c.volume_ratio, 1e-12) << PrimitiveName(c.shape);
    // Every vertex is on the surface and the farthest points (corners, rim) are vertices.
    double rmax = 0;
    for (int i = 0; i < m.num_vertices(); ++i) rmax = std::max(rmax, m.vertices.col(i).norm());
    EXPECT_NEAR(rmax, Circumradius(c.shape), 1e-15) << PrimitiveName(c.shape);
    EXPECT_TRUE(AnalyzeMesh(m).watertight);
  }
  EXPECT_NEAR(SurfaceArea(Box{Eigen::Vector3d(0.1, 0.2, 0.3)}), 0.22, 1e-15);
  // Sphere: vertices on the sphere; the facets lie inside by at most r (1 - cos(sqrt(2) pi/n))
  // (angular circumradius of a facet at most sqrt(2) pi/n), so the volume is bracketed.
  const double r = 0.05;
  const TriangleMesh s = Tessellate(Make(Sphere{r}), kN);
  const double deficit = r * (1 - std::cos(std::sqrt(2.0) * M_PI / kN));
  const double v = ComputeMassProperties(s, true).volume;
  EXPECT_LE(v, Volume(Sphere{r}));
  EXPECT_GE(v, Volume(Sphere{r - deficit}));
  // Lateral area of a frustum: pi (rb + rt) slant.
  EXPECT_NEAR(SurfaceArea(Cone{0.04, 0.01, 0.15}),
              M_PI * (0.04 * 0.04 + 0.01 * 0.01 + 0.05 * std::hypot(0.03, 0.15)), 1e-15);
}

TEST(PrimitiveTest, BoundsContainTheTessellationWithinTheChordError) {
  std::mt19937_64 rng(7);
  constexpr int kN = 64;
  const Shape shapes[] = {Box{Eigen::Vector3d(0.1, 0.05, 0.02)}, Sphere{0.04}, Cylinder{0.03, 0.2},
                          Cone{0.05, 0.02, 0.1}};
  for (const auto& shape : shapes) {
    for (int trial = 0; trial < 5; ++trial) {
      const Primitive p = Make(shape, testing::RandomPose(rng));
      const Eigen::AlignedBox3d exact = PrimitiveBounds(p);
      const Eigen::AlignedBox3d mesh = MeshBounds(Tessellate(p, kN));
      // Polygon support function vs circle: at most r (1 - cos(pi/n)) smaller; sphere facets
      // as above (sqrt(2) pi/n). 0.05 m is the largest radius used.
      const double tol = 0.05 * (1 - std::cos(std::sqrt(2.0) * M_PI / kN)) + 1e-12;
      EXPECT_TRUE(exact.contains(mesh)) << PrimitiveName(shape);
      EXPECT_LE((exact.min() - mesh.min()).cwiseAbs().maxCoeff(), tol) << PrimitiveName(shape);
      EXPECT_LE((exact.max() - mesh.max()).cwiseAbs().maxCoeff(), tol) << PrimitiveName(shape);
    }
  }
}

TEST(IntersectRayTest, AnalyticCases) {
  const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kZ = Eigen::Vector3d::UnitZ();
  auto hit = IntersectRay(Make(Box{Eigen::Vector3d(0.1, 0.2, 0.3)}), kX, -kX);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.95, 1e-15);
  EXPECT_TRUE(hit->face_normal.isApprox(kX));
  EXPECT_EQ(hit->triangle, -1);
  hit = IntersectRay(Make(Sphere{0.05}), kZ, -2 * kZ);  // direction length is irrelevant
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.95, 1e-15);
  EXPECT_TRUE(hit->smooth_normal.isApprox(kZ));
  hit = IntersectRay(Make(Cylinder{0.03, 0.12}), kZ, -kZ);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.94, 1e-15);
  hit = IntersectRay(Make(Cylinder{0.03, 0.12}), kX, -kX);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.97, 1e-15);
  // Frustum side at z = 0 has radius (rb + rt)/2 = 0.025 and outward normal ~ (h, 0, rb - rt).
  hit = IntersectRay(Make(Cone{0.04, 0.01, 0.15}), kX, -kX);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.975, 1e-15);
  EXPECT_TRUE(hit->face_normal.isApprox(Eigen::Vector3d(0.15, 0, 0.03).normalized(), 1e-14));
  // From inside: the exit point; missing and t_max.
  hit = IntersectRay(Make(Sphere{0.05}), Eigen::Vector3d::Zero(), kX);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.05, 1e-15);
  EXPECT_FALSE(IntersectRay(Make(Sphere{0.05}), kX, kX));
  EXPECT_FALSE(IntersectRay(Make(Sphere{0.05}), kX, -kX, 0.9));
  EXPECT_TRUE(IntersectRay(Make(Sphere{0.05}), kX, -kX, 0.96));
  EXPECT_FALSE(IntersectRay(Make(Sphere{0.05}), kX, Eigen::Vector3d::Zero()));
}

// Hits of random rays: the point is on the surface (signed distance ~ 0, an independent
// implementation), the normal equals the distance gradient there, and the mesh ray caster on a
// fine tessellation agrees within the chord error.
TEST(IntersectRayTest, AgreesWithSignedDistanceAndTessellation) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  constexpr int kN = 256;
  const Shape shapes[] = {Box{Eigen::Vector3d(0.1, 0.05, 0.02)}, Sphere{0.04}, Cylinder{0.03, 0.2},
                          Cone{0.05, 0.02, 0.1}, Cone{0.0, 0.04, 0.1}};
  for (const auto& shape : shapes) {
    const Primitive p = Make(shape, testing::RandomPose(rng));
    const MeshRayCaster caster(Tessellate(p, kN));
    int hits = 0;
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d dir(n(rng), n(rng), n(rng));
      // Aim at a point well inside (within 0.3 of the smallest half-dimension of the centre).
      const Eigen::Vector3d target =
          p.X_OP.translation() + 0.003 * Eigen::Vector3d(n(rng), n(rng), n(rng));
      const Eigen::Vector3d origin = target - 0.5 * dir.normalized();
      const auto hit = IntersectRay(p, origin, dir);
      ASSERT_TRUE(hit) << PrimitiveName(shape);  // a ray through an interior point must hit
      ++hits;
      const SignedDistanceResult sd = PrimitiveSignedDistance(p, hit->p_OH);
      EXPECT_NEAR(sd.distance, 0, 1e-12) << PrimitiveName(shape);
      // Off edges/rims the normal is the gradient (edges have measure zero: ignore |dot| ~ 1).
      EXPECT_GT(hit->face_normal.dot(sd.gradient), 1 - 1e-9) << PrimitiveName(shape);
      EXPECT_LT(hit->face_normal.dot(dir), 0);  // entering from outside
      const auto mesh_hit = caster.CastRay(origin, dir);
      ASSERT_TRUE(mesh_hit);
      // Chord error of the 256-gon: r (1 - cos(sqrt(2) pi / n)) <= 0.05 * 1.5e-4 = 7.5e-6 m,
      // divided by the cosine of the incidence angle (rays aimed near the centre: > 0.2).
      EXPECT_NEAR(mesh_hit->t, hit->t, 4e-5) << PrimitiveName(shape);
    }
    EXPECT_EQ(hits, 300);
  }
}

TEST(PrimitiveSignedDistanceTest, SphereAndBoxClosedForms) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const Eigen::Isometry3d X = testing::RandomPose(rng);
  const Primitive sphere = Make(Sphere{0.04}, X);
  const Primitive box = Make(Box{Eigen::Vector3d(0.1, 0.06, 0.02)}, X);
  // The box tessellation is the exact surface: the mesh distance field is an independent exact
  // reference (1e-12: round-off only).
  const MeshDistanceField box_field(Tessellate(box));
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d q = X.translation() + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const SignedDistanceResult s = PrimitiveSignedDistance(sphere, q);
    EXPECT_NEAR(s.distance, (q - X.translation()).norm() - 0.04, 1e-15);
    EXPECT_NEAR((s.closest_point - X.translation()).norm(), 0.04, 1e-15);
    const SignedDistanceResult b = PrimitiveSignedDistance(box, q);
    const SignedDistanceResult m = box_field.SignedDistance(q);
    EXPECT_NEAR(b.distance, m.distance, 1e-12);
    EXPECT_LT((b.closest_point - m.closest_point).norm(),
              1e-9 + (std::abs(b.distance) < 1e-9 ? 1 : 0));
    // closest = q - d grad on both sides of the surface.
    EXPECT_LT((q - b.distance * b.gradient - b.closest_point).norm(), 1e-12);
    EXPECT_NEAR(b.gradient.norm(), 1, 1e-12);
  }
}

TEST(PrimitiveSignedDistanceTest, CylinderAndConeAgainstFineTessellation) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  constexpr int kN = 512;
  const Shape shapes[] = {Cylinder{0.03, 0.2}, Cone{0.05, 0.02, 0.1}, Cone{0.0, 0.04, 0.1}};
  for (const auto& shape : shapes) {
    const Primitive p = Make(shape, testing::RandomPose(rng));
    const MeshDistanceField field(Tessellate(p, kN));
    // Chord error of the 512-gon: 0.05 (1 - cos(pi/512)) = 9.4e-7 m.
    const double chord = 0.05 * (1 - std::cos(M_PI / kN)) + 1e-12;
    for (int i = 0; i < 1000; ++i) {
      const Eigen::Vector3d q = p.X_OP.translation() + Eigen::Vector3d(u(rng), u(rng), u(rng));
      const SignedDistanceResult a = PrimitiveSignedDistance(p, q);
      const SignedDistanceResult m = field.SignedDistance(q);
      EXPECT_NEAR(a.distance, m.distance, chord) << PrimitiveName(shape);
      EXPECT_LT((q - a.distance * a.gradient - a.closest_point).norm(), 1e-12);
      if (a.distance > 1e-4) {
        // Outside a convex body the distance is C1 with Hessian norm <= 1/d; across the border
        // of two closest-feature regions the Hessian jumps, so central differences with step h
        // err by at most ~h / d (plus round-off 2e-16 * 0.2 / h).
        const double h = 1e-7;
        Eigen::Vector3d fd;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
          fd[k] = (PrimitiveSignedDistance(p, q + e).distance -
                   PrimitiveSignedDistance(p, q - e).distance) /
                  (2 * h);
        }
        const double tol = h / a.distance + 1e-8;
        EXPECT_LT((fd - a.gradient).norm(), tol) << PrimitiveName(shape);
      }
    }
  }
}

}  // namespace
}  // namespace trigrasp::meshes

// Primitive fitting: recovery of random tessellated primitives, and the YCB shape classes.
#include "meshes/primitive_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <string>

#include "meshes/convex_hull.h"
#include "meshes/internal/revolution.h"
#include "meshes/object_model.h"
#include "tests/meshes/test_util.h"

namespace trigrasp::meshes {
namespace {

// Acceptance of the issue: volume within 5 %, axis within 3 degrees.
constexpr double kVolumeTol = 0.05;
const double kCosAxisTol = std::cos(3.0 * M_PI / 180.0);

Primitive Placed(const Shape& s, std::mt19937_64& rng) {
  Primitive p;
  p.shape = s;
  p.X_OP = testing::RandomPose(rng);
  return p;
}

TEST(FitPrimitiveTest, RecoversRandomBoxes) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.02, 0.2);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::Vector3d size(u(rng), u(rng), u(rng));
    const Primitive truth = Placed(Box{size}, rng);
    const FitResult r = FitPrimitive(Tessellate(truth));
    ASSERT_EQ(PrimitiveName(r.best.shape), "box") << size.transpose();
    EXPECT_NEAR(Volume(r.best.shape) / Volume(truth.shape), 1, kVolumeTol);
    // Each fitted axis is within 3 degrees of some true axis (edges of any length).
    const Eigen::Matrix3d A = r.best.X_OP.linear(), T = truth.X_OP.linear();
    for (int k = 0; k < 3; ++k)
      EXPECT_GT((T.transpose() * A.col(k)).cwiseAbs().maxCoeff(), kCosAxisTol);
    EXPECT_LT((r.best.X_OP.translation() - truth.X_OP.translation()).norm(), 1e-3);
    EXPECT_GT(r.fit_score, 0.95);  // the exact box is among the candidate orientations
  }
}

TEST(FitPrimitiveTest, RecoversRandomCylinders) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> r_dist(0.01, 0.06), h_dist(0.02, 0.25);
  for (int trial = 0; trial < 6; ++trial) {
    const Cylinder c{r_dist(rng), h_dist(rng)};
    const Primitive truth = Placed(c, rng);
    const FitResult r = FitPrimitive(Tessellate(truth, 48));
    ASSERT_EQ(PrimitiveName(r.best.shape), "cylinder") << c.radius << " " << c.height;
    EXPECT_NEAR(Volume(r.best.shape) / Volume(truth.shape), 1, kVolumeTol);
    EXPECT_GT(std::abs(r.best.X_OP.linear().col(2).dot(truth.X_OP.linear().col(2))), kCosAxisTol);
  }
}

TEST(FitPrimitiveTest, RecoversRandomSpheres) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> r_dist(0.01, 0.1);
  for (int trial = 0; trial < 4; ++trial) {
    const Primitive truth = Placed(Sphere{r_dist(rng)}, rng);
    const FitResult r = FitPrimitive(Tessellate(truth, 32));
    ASSERT_EQ(PrimitiveName(r.best.shape), "sphere");
    // Minimum enclosing sphere of vertices on the sphere: the sphere itself (1e-9 relative).
    EXPECT_NEAR(std::get<Sphere>(r.best.shape).radius / std::get<Sphere>(truth.shape).radius, 1,
                1e-9);
  }
}

TEST(FitPrimitiveTest, RecoversRandomFrusta) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> rb(0.03, 0.06), taper(0.3, 0.9), h(0.05, 0.2);
  for (int trial = 0; trial < 6; ++trial) {
    const double b = rb(rng);
    const Cone k{b, b * (1 - taper(rng)), h(rng)};
    const Primitive truth = Placed(k, rng);
    const FitResult r = FitPrimitive(Tessellate(truth, 48));
    ASSERT_EQ(PrimitiveName(r.best.shape), "cone")
        << k.bottom_radius << " " << k.top_radius << " " << k.height;
    EXPECT_NEAR(Volume(r.best.shape) / Volume(truth.shape), 1, kVolumeTol);
    // bottom_radius >= top_radius by convention, so the axes agree in sign too.
    EXPECT_GT(r.best.X_OP.linear().col(2).dot(truth.X_OP.linear().col(2)), kCosAxisTol);
  }
}

// Scan-like shapes that are not exact primitives: flattened ellipsoids, superellipsoid "rounded"
// boxes and rounded cylinders (exponent 8), each with 0.4 % radial noise, random sizes.
TriangleMesh Deformed(int kind, const Eigen::Vector3d& s, std::mt19937_64& rng) {
  Primitive unit;
  unit.shape = Sphere{1.0};
  TriangleMesh m = Tessellate(unit, 64);
  std::normal_distribution<double> noise(0.0, 0.004);
  for (int i = 0; i < m.num_vertices(); ++i) {
    const Eigen::Vector3d u = m.vertices.col(i);
    double n = 1;
    if (kind == 1) {
      n = std::pow(std::pow(std::abs(u.x()), 8) + std::pow(std::abs(u.y()), 8) +
                       std::pow(std::abs(u.z()), 8),
                   0.125);
    } else if (kind == 2) {
      n = std::pow(std::pow(std::hypot(u.x(), u.y()), 8) + std::pow(std::abs(u.z()), 8), 0.125);
    }
    m.vertices.col(i) = (u / n).cwiseProduct(s) * (1 + noise(rng));
  }
  return m;
}

TEST(FitPrimitiveTest, ClassifiesNoisyRoundedShapes) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.02, 0.12), flat(0.82, 1.0);
  const char* expected[] = {"sphere", "box", "cylinder"};
  for (int kind = 0; kind < 3; ++kind) {
    for (int trial = 0; trial < 4; ++trial) {
      Eigen::Vector3d s(u(rng), u(rng), u(rng));
      if (kind == 0) s = s.x() * Eigen::Vector3d(1, flat(rng), flat(rng));  // up to 18 % flattened
      if (kind == 2) s.y() = s.x();
      const Primitive truth = Placed(Sphere{1.0}, rng);  // only its pose is used
      const FitResult r = FitPrimitive(TransformMesh(Deformed(kind, s, rng), truth.X_OP));
      EXPECT_EQ(PrimitiveName(r.best.shape), expected[kind]) << s.transpose();
    }
  }
}

double Taper(const Cone& k) { return (k.bottom_radius - k.top_radius) / k.bottom_radius; }

// The choice is one of the candidates, admissible, and the simplest admissible class within the
// parsimony margin of the best admissible score (FitOptions).
void ExpectConsistentChoice(const FitResult& r, const FitOptions& options = {}) {
  ASSERT_EQ(r.candidates.size(), 4u);
  ASSERT_GE(r.best_index, 0);
  ASSERT_LT(r.best_index, 4);
  const FitCandidate& chosen = r.candidates[r.best_index];
  EXPECT_EQ(r.best.shape.index(), chosen.primitive.shape.index());
  EXPECT_EQ(r.fit_score, chosen.fit_score);
  if (const auto* k = std::get_if<Cone>(&chosen.primitive.shape)) {
    EXPECT_GE(Taper(*k), options.min_cone_taper);
  }
  double best_admissible = 0;
  for (const auto& c : r.candidates) {
    const auto* k = std::get_if<Cone>(&c.primitive.shape);
    if (k == nullptr || Taper(*k) >= options.min_cone_taper) {
      best_admissible = std::max(best_admissible, c.fit_score);
    }
  }
  EXPECT_GE(chosen.fit_score, best_admissible - options.parsimony_margin);
}

// A frustum tapering by 10 % (under min_cone_taper = 20 %): its own cone candidate is the best by
// far, and every admissible class is outside the parsimony margin of it (the enclosing cylinder
// has volume ratio (1 + 0.9 + 0.81) / 3 = 0.903, the box pi/4 of that), so the choice falls back
// to the best admissible class: the cylinder of the bottom radius and the full height.
TEST(FitPrimitiveTest, FrustumThatDoesNotTaperFallsBackToTheCylinder) {
  const Cone truth{0.04, 0.036, 0.1};
  const FitResult r = FitPrimitive(Tessellate(Primitive{truth}, 64));
  ExpectConsistentChoice(r);
  // The case this test is about: the top score is a cone that is not admissible.
  const auto& cone = r.candidates[3];
  ASSERT_TRUE(std::holds_alternative<Cone>(cone.primitive.shape));
  EXPECT_LT(Taper(std::get<Cone>(cone.primitive.shape)), 0.2);
  for (int i = 0; i < 3; ++i) EXPECT_LT(r.candidates[i].fit_score, cone.fit_score - 0.03);
  ASSERT_TRUE(std::holds_alternative<Cylinder>(r.best.shape)) << PrimitiveName(r.best.shape);
  // Tessellation vertices lie on the bottom circle: the minimum enclosing circle is exact.
  EXPECT_NEAR(std::get<Cylinder>(r.best.shape).radius, truth.bottom_radius, 1e-9);
  EXPECT_NEAR(std::get<Cylinder>(r.best.shape).height, truth.height, 1e-9);
  // Hull of the 64-gon frustum over the cylinder: 0.903 times the polygon-to-circle area ratio
  // (64 / 2pi) sin(2pi / 64) = 0.99839.
  const double ratio = (1 + 0.9 + 0.81) / 3 * 64 / (2 * M_PI) * std::sin(2 * M_PI / 64);
  EXPECT_NEAR(r.candidates[r.best_index].volume_ratio, ratio, 1e-6);
}

// A closed thin-walled cup (outer wall, rim, inner wall, inner bottom), axis z, bottom at z0.
TriangleMesh CupShell(double r_bottom, double r_top, double height, double wall, double z0) {
  const double slope = (r_top - r_bottom) / height;
  TriangleMesh m = internal::RevolveProfile({{0, z0},
                                             {r_bottom, z0},
                                             {r_top, z0 + height},
                                             {r_top - wall, z0 + height},
                                             {r_bottom - wall + slope * wall, z0 + wall},
                                             {0, z0 + wall}},
                                            64);
  if (ComputeMassProperties(m, true).volume < 0) m.triangles.row(1).swap(m.triangles.row(2));
  return m;
}

// Stacked paper cups (a scan of a cup stack): nested thin shells, each widening by 12 % towards
// its rim. The stack's best fit is a frustum that does not taper enough to be admissible.
TEST(FitPrimitiveTest, StackedCupsChooseAnAdmissibleClass) {
  for (int cups = 1; cups <= 4; ++cups) {
    TriangleMesh stack;
    for (int i = 0; i < cups; ++i)
      AppendMesh(CupShell(0.03, 0.034, 0.09, 0.002, 0.012 * i), &stack);
    const FitResult r = FitPrimitive(stack);
    SCOPED_TRACE(cups);
    ExpectConsistentChoice(r);
    // The case this test is about: the best score is a frustum tapering by under 20 %.
    const auto& cone = std::get<Cone>(r.candidates[3].primitive.shape);
    EXPECT_LT(Taper(cone), 0.2);
    for (int i = 0; i < 3; ++i) EXPECT_LT(r.candidates[i].fit_score, r.candidates[3].fit_score);
    EXPECT_EQ(PrimitiveName(r.best.shape), "cylinder");
  }
}

TEST(FitPrimitiveTest, EveryCandidateEnclosesTheMesh) {
  const TriangleMesh mesh = LoadMesh(testing::YcbPath("025_mug"));
  const FitResult r = FitPrimitive(mesh);
  ASSERT_EQ(r.candidates.size(), 4u);
  for (const auto& c : r.candidates) {
    double worst = -1;
    for (int i = 0; i < mesh.num_vertices(); ++i) {
      worst = std::max(worst, PrimitiveSignedDistance(c.primitive, mesh.vertices.col(i)).distance);
    }
    EXPECT_LT(worst, 1e-9) << PrimitiveName(c.primitive.shape);  // inside or on (round-off)
    EXPECT_GT(c.fit_score, 0);
    EXPECT_LE(c.fit_score, 1);
    EXPECT_LE(c.volume_ratio, 1);
  }
  EXPECT_EQ(PrimitiveName(r.best.shape), PrimitiveName(r.candidates[r.best_index].primitive.shape));
}

// Vertices strictly inside the polytope of the extreme vertices are dropped before the hull is
// computed; on non-convex scans (most vertices interior) the hull stays the exact hull of all
// vertices: the volume each candidate's score uses equals Qhull's on every vertex.
TEST(FitPrimitiveTest, DroppingInteriorVerticesKeepsTheExactHull) {
  for (const char* name : {"025_mug", "035_power_drill", "048_hammer"}) {
    const TriangleMesh mesh = LoadMesh(testing::YcbPath(name));
    const double exact =
        ComputeMassProperties(ComputeConvexHull(mesh.vertices, "test").mesh, true).volume;
    for (const FitCandidate& c : FitPrimitive(mesh).candidates) {
      EXPECT_NEAR(c.volume_ratio * Volume(c.primitive.shape), exact, 1e-12 * exact) << name;
    }
  }
}

// A hull from a subset of the vertices (FitOptions::hull_points) on a finely tessellated
// ellipsoid (~4.6 k vertices, all on the hull) against the exact hull. A polytope inscribed in a
// sphere of radius r with N evenly spread vertices has edges a with (sqrt(3)/4) a^2 =
// 4 pi r^2 / (2 N) and facet sagittas <= a^2 / (8 r), so it misses at most 3 a^2 / (8 r^2) =
// 4.4 / N of the volume: 0.5 % for N = 1000; the stride subsample is less even, so 1.5 % is
// allowed. The hull volume each candidate's score uses (volume_ratio x its volume) lies within
// that below the exact one, and every candidate still encloses every vertex. (The candidates
// themselves may differ: the axis searches start from the hull's face normals.)
TEST(FitPrimitiveTest, SubsetHullOfALargeMeshStaysCloseAndStillEncloses) {
  Primitive sphere;
  sphere.shape = Sphere{0.05};
  TriangleMesh mesh = Tessellate(sphere, 96);
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    mesh.vertices.col(i) = mesh.vertices.col(i).cwiseProduct(Eigen::Vector3d(1.0, 0.8, 0.6));
  }
  ASSERT_GT(mesh.num_vertices(), 4000);
  const FitResult exact = FitPrimitive(mesh);
  const FitCandidate& e = exact.candidates[0];
  const double exact_hull = e.volume_ratio * Volume(e.primitive.shape);
  FitOptions options;
  options.hull_points = 1000;
  const FitResult subset = FitPrimitive(mesh, options);
  for (const FitCandidate& c : subset.candidates) {
    const std::string name = PrimitiveName(c.primitive.shape);
    ASSERT_LT(c.volume_ratio, 1) << name;  // else the ratio was clamped and hides the volume
    const double hull = c.volume_ratio * Volume(c.primitive.shape);
    EXPECT_LE(hull, exact_hull * (1 + 1e-12)) << name;
    EXPECT_GE(hull, exact_hull * (1 - 0.015)) << name;
    EXPECT_LT(hull, exact_hull * (1 - 1e-6)) << name;  // it is a subset's hull
    double worst = -1;
    for (int i = 0; i < mesh.num_vertices(); ++i) {
      worst = std::max(worst, PrimitiveSignedDistance(c.primitive, mesh.vertices.col(i)).distance);
    }
    EXPECT_LT(worst, 1e-9) << name;  // inside or on (round-off)
  }
}

TEST(FitPrimitiveTest, PrimitiveBackedObjectReturnsItself) {
  const ObjectModel o = LoadObject("cylinder:0.03,0.12");
  const FitResult r = FitPrimitive(o);
  ASSERT_TRUE(std::holds_alternative<Cylinder>(r.best.shape));
  EXPECT_EQ(std::get<Cylinder>(r.best.shape).radius, 0.03);
  EXPECT_EQ(std::get<Cylinder>(r.best.shape).height, 0.12);
}

// The shape classes of the bundled scans are read from meshes/data/SOURCES.md (not copied
// here): every box, cylinder and sphere object must be fitted with its class.
TEST(FitPrimitiveTest, YcbShapeClassesFromSourcesMd) {
  std::ifstream in(std::string(TRIGRASP_SOURCE_DIR) + "/meshes/data/SOURCES.md");
  ASSERT_TRUE(in);
  const std::regex row(R"(^\| `ycb/([0-9a-z_]+)\.obj` \| ([^|]+) \|)");
  std::map<std::string, std::string> expected;
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    const std::string cls = m[2];
    // Classes like "box (flat)", "thin cylinder", "sphere-like"; not "cylinder + handle".
    if (cls.find('+') != std::string::npos) continue;
    for (const char* c : {"box", "cylinder", "sphere"}) {
      if (cls.find(c) != std::string::npos) expected[m[1]] = c;
    }
  }
  ASSERT_GE(expected.size(), 14u);  // 5 boxes, 4 cylinders, 5 spheres in the bundled table
  for (const auto& [name, cls] : expected) {
    const FitResult r = FitPrimitive(LoadMesh(testing::YcbPath(name)));
    EXPECT_EQ(PrimitiveName(r.best.shape), cls) << name;
  }
}

}  // namespace
}  // namespace trigrasp::meshes

// ObjectModel: center / torque scale vs analytic values, primitive-backed exact queries, loading.
#include "meshes/object_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "meshes/procedural.h"
#include "tests/meshes/test_util.h"

namespace trigrasp::meshes {
namespace {

Primitive Placed(const Shape& s, std::mt19937_64& rng) {
  Primitive p;
  p.shape = s;
  p.X_OP = testing::RandomPose(rng);
  return p;
}

// A mesh object of a tessellated primitive: its volume centroid and max vertex distance.
// Box: the tessellation is exact. Sphere, cylinder: the tessellation is symmetric about the
// centre (point reflection through the centre maps the vertex set to itself: rings at angles
// 2 pi j / n, n even, and bands symmetric in z), so the centroid is the centre to round-off and
// the rim/corner vertices lie exactly on the circumsphere.
TEST(ObjectModelTest, CenterAndTorqueScaleOfSymmetricTessellations) {
  std::mt19937_64 rng(1);
  const Shape shapes[] = {Box{Eigen::Vector3d(0.1, 0.05, 0.02)}, Sphere{0.04}, Cylinder{0.03, 0.2}};
  for (const auto& s : shapes) {
    const Primitive p = Placed(s, rng);
    const ObjectModel o = ObjectModel::FromMesh(Tessellate(p, 64), PrimitiveName(s));
    EXPECT_TRUE(o.solid());
    EXPECT_LT((o.center() - p.X_OP.translation()).norm(), 1e-15 * 1e3) << PrimitiveName(s);
    EXPECT_NEAR(o.torque_scale(), Circumradius(s), 1e-14) << PrimitiveName(s);
  }
}

// Frustum: every cross-section is a regular n-gon of circumradius r(z), area k r(z)^2, so the
// centroid height is the continuous formula, exactly:
//   z_c = h (rb^2 + 2 rb rt + 3 rt^2) / (4 (rb^2 + rb rt + rt^2)) from the bottom,
// and rho = max over the two rims of hypot(r, z - z_c).
TEST(ObjectModelTest, CenterAndTorqueScaleOfATessellatedFrustum) {
  std::mt19937_64 rng(2);
  for (const Cone& k : {Cone{0.05, 0.02, 0.1}, Cone{0.0, 0.04, 0.12}}) {
    const Primitive p = Placed(k, rng);
    const ObjectModel o = ObjectModel::FromMesh(Tessellate(p, 64), "cone");
    const double a = k.bottom_radius, b = k.top_radius, h = k.height;
    const double zc = h * (a * a + 2 * a * b + 3 * b * b) / (4 * (a * a + a * b + b * b)) - h / 2;
    const Eigen::Vector3d expected = p.X_OP * Eigen::Vector3d(0, 0, zc);
    EXPECT_LT((o.center() - expected).norm(), 1e-12);
    const double rho = std::max(std::hypot(a, -h / 2 - zc), std::hypot(b, h / 2 - zc));
    EXPECT_NEAR(o.torque_scale(), rho, 1e-12);
  }
}

TEST(ObjectModelTest, OpenMeshUsesTheSurfaceCentroid) {
  // A box without its top (z = +h/2) face: area-weighted centroid of the five remaining faces.
  Primitive p;
  p.shape = Box{Eigen::Vector3d(0.1, 0.06, 0.04)};
  TriangleMesh m = Tessellate(p);
  TriangleMesh open = m;
  int kept = 0;
  for (int t = 0; t < m.num_triangles(); ++t) {
    bool top = true;
    for (int k = 0; k < 3; ++k) top = top && m.vertices(2, m.triangles(k, t)) > 0;
    if (!top) open.triangles.col(kept++) = m.triangles.col(t);
  }
  open.triangles.conservativeResize(3, kept);
  ASSERT_EQ(kept, 10);
  const ObjectModel o = ObjectModel::FromMesh(open, "open box");
  EXPECT_FALSE(o.solid());
  EXPECT_FALSE(o.report().closed);
  // Faces: bottom 0.1x0.06 at z=-0.02; x-faces 0.06x0.04 at z=0 (x2); y-faces 0.1x0.04 (x2).
  const double bottom = 0.1 * 0.06, sides = 2 * 0.06 * 0.04 + 2 * 0.1 * 0.04;
  const double zc = bottom * -0.02 / (bottom + sides);
  EXPECT_TRUE(o.center().isApprox(Eigen::Vector3d(0, 0, zc), 1e-12));
  EXPECT_NEAR(o.surface_area(), bottom + sides, 1e-15);
  EXPECT_EQ(o.volume(), 0);
}

TEST(ObjectModelTest, PrimitiveBackedQueriesAreExact) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.05);
  const Primitive sphere = Placed(Sphere{0.035}, rng);
  const Primitive box = Placed(Box{Eigen::Vector3d(0.06, 0.04, 0.2)}, rng);
  const ObjectModel so = ObjectModel::FromPrimitive(sphere, "sphere");
  const ObjectModel bo = ObjectModel::FromPrimitive(box, "box");
  EXPECT_TRUE(so.analytic().has_value());
  EXPECT_EQ(so.center(), sphere.X_OP.translation());
  EXPECT_EQ(so.torque_scale(), 0.035);
  EXPECT_NEAR(bo.torque_scale(), 0.5 * std::sqrt(0.06 * 0.06 + 0.04 * 0.04 + 0.2 * 0.2), 1e-15);
  EXPECT_NEAR(bo.volume(), 0.06 * 0.04 * 0.2, 1e-18);
  // The box tessellation is its exact surface: a second, independent distance reference.
  const MeshDistanceField box_mesh(Tessellate(box));
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d p = sphere.X_OP.translation() + Eigen::Vector3d(n(rng), n(rng), n(rng));
    // Contract: signed distances of primitive-backed objects to 1e-6 (here round-off, 1e-15).
    EXPECT_NEAR(so.SignedDistance(p).distance, (p - sphere.X_OP.translation()).norm() - 0.035,
                1e-15);
    const Eigen::Vector3d q = box.X_OP.translation() + Eigen::Vector3d(n(rng), n(rng), 2 * n(rng));
    EXPECT_NEAR(bo.SignedDistance(q).distance, box_mesh.SignedDistance(q).distance, 1e-12);
  }
  // Rays: exact sphere hit from outside, triangle -1.
  const Eigen::Vector3d c = sphere.X_OP.translation();
  const auto hit = so.CastRay(c + Eigen::Vector3d(0.2, 0, 0), -Eigen::Vector3d::UnitX());
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.2 - 0.035, 1e-15);
  EXPECT_EQ(hit->triangle, -1);
  // Exact bounds of a sphere.
  EXPECT_TRUE(so.bounds().min().isApprox(c - Eigen::Vector3d::Constant(0.035)));
}

// The banded signed distance against the exact one, at random points around closed scans with
// thin walls (a bowl, scissors: a far point may first find the wall's other face, whose pseudo-
// normal gives the wrong side, so the sign must come from the ray) and a round one: within the
// band it is the exact result; beyond it the sign is exact and |d| <= |distance| <= 1.05 |d|,
// the closest point a surface point at that distance. The tolerance is the query's own bound.
TEST(ObjectModelTest, BandedSignedDistanceIsExactNearAndWithinToleranceFar) {
  constexpr double kBand = 0.003, kTol = 0.05;
  int inside = 0;
  for (const char* name : {"024_bowl", "037_scissors", "013_apple"}) {
    const ObjectModel o = LoadObject(testing::YcbPath(name));
    ASSERT_TRUE(o.solid()) << name;
    const Eigen::AlignedBox3d box = o.bounds();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int near = 0, far = 0, inexact = 0;
    for (int i = 0; i < 600; ++i) {
      const Eigen::Vector3d margin = Eigen::Vector3d::Constant(i % 2 ? 0.06 : 0.005);
      const Eigen::Vector3d p =
          box.min() - margin +
          (box.sizes() + 2 * margin).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      const SignedDistanceResult exact = o.SignedDistance(p);
      const SignedDistanceResult r = o.SignedDistance(p, kBand, kTol);
      inside += exact.distance < 0;
      if (std::abs(exact.distance) < kBand) {
        ++near;
        EXPECT_EQ(r.distance, exact.distance) << name << " " << p.transpose();
        EXPECT_EQ(r.closest_point, exact.closest_point);
        continue;
      }
      ++far;
      EXPECT_EQ(r.distance < 0, exact.distance < 0) << name << " " << p.transpose();
      EXPECT_GE(std::abs(r.distance), std::abs(exact.distance) - 1e-15);
      EXPECT_LE(std::abs(r.distance), (1 + kTol) * std::abs(exact.distance) + 1e-15);
      EXPECT_NEAR((p - r.closest_point).norm(), std::abs(r.distance), 1e-12);
      EXPECT_LT(std::abs(o.SignedDistance(r.closest_point).distance), 1e-12);
      inexact += std::abs(r.distance) > std::abs(exact.distance) + 1e-12;
    }
    // Both regimes, and far queries that did stop early.
    EXPECT_GT(near, 20) << name;
    EXPECT_GT(far, 200) << name;
    EXPECT_GT(inexact, 20) << name;
  }
  EXPECT_GT(inside, 30);  // and both sides
}

// An open mesh has no inside for a ray to find: its banded query is the exact one.
TEST(ObjectModelTest, BandedSignedDistanceOfAnOpenMeshIsExact) {
  Primitive sphere;
  sphere.shape = Sphere{0.05};
  TriangleMesh mesh = Tessellate(sphere, 24);
  mesh.triangles.conservativeResize(3, mesh.num_triangles() - 4);  // a hole at one pole
  const ObjectModel o = ObjectModel::FromMesh(mesh, "open sphere");
  ASSERT_FALSE(o.solid());
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    EXPECT_EQ(o.SignedDistance(p, 0.001, 0.05).distance, o.SignedDistance(p).distance);
  }
}

// SignedDistanceBelow against the full query, for positive and negative bounds: the same result
// wherever d < bound (inside points at any depth, and the bowl's and scissors' thin walls), false
// exactly where d >= bound; on closed scans, an open mesh and an analytic primitive.
TEST(ObjectModelTest, SignedDistanceBelowAgreesWithTheFullQuery) {
  Primitive sphere;
  sphere.shape = Sphere{0.05};
  TriangleMesh open = Tessellate(sphere, 24);
  open.triangles.conservativeResize(3, open.num_triangles() - 4);
  std::mt19937_64 rng(13);
  for (const ObjectModel& o :
       {LoadObject("024_bowl"), LoadObject("037_scissors"), LoadObject("013_apple"),
        ObjectModel::FromMesh(open, "open sphere"), LoadObject("cylinder:0.03,0.1")}) {
    const double r = o.torque_scale();
    std::normal_distribution<double> n(0.0, 0.6 * r);
    std::uniform_real_distribution<double> log_bound(std::log(1e-5), std::log(0.05));
    int below = 0, above = 0, inside = 0;
    std::normal_distribution<double> near(0.0, 0.003);
    std::uniform_int_distribution<int> vertex(0, o.mesh().num_vertices() - 1);
    for (int i = 0; i < 1500; ++i) {
      // Half anywhere around the object, half within millimetres of its surface.
      const Eigen::Vector3d p =
          i % 2 == 0 ? Eigen::Vector3d(o.center() + Eigen::Vector3d(n(rng), n(rng), n(rng)))
                     : Eigen::Vector3d(o.mesh().vertices.col(vertex(rng)) +
                                       Eigen::Vector3d(near(rng), near(rng), near(rng)));
      const double bound = (i % 3 == 0 ? -1 : 1) * std::exp(log_bound(rng));
      const SignedDistanceResult full = o.SignedDistance(p);
      SignedDistanceResult got;
      got.distance = 123;
      const bool found = o.SignedDistanceBelow(p, bound, &got);
      ASSERT_EQ(found, full.distance < bound) << o.source() << " at " << p.transpose() << ", d "
                                              << full.distance << ", bound " << bound;
      if (found) {
        EXPECT_EQ(got.distance, full.distance);
        EXPECT_EQ(got.gradient, full.gradient);
        EXPECT_EQ(got.closest_point, full.closest_point);
        ++below;
        inside += full.distance < 0;
      } else {
        EXPECT_EQ(got.distance, 123);
        ++above;
      }
    }
    // Both answers, and inside points, occur for every object.
    EXPECT_GT(below, 100) << o.source();
    EXPECT_GT(above, 100) << o.source();
    EXPECT_GT(inside, 20) << o.source();
  }
  EXPECT_THROW(LoadObject("013_apple")
                   .SignedDistanceBelow(Eigen::Vector3d::Zero(),
                                        std::numeric_limits<double>::infinity(), nullptr),
               std::invalid_argument);
}

TEST(ObjectModelConcurrency, FirstQueriesFromSeveralThreadsMatchOwnStructures) {
  // The query structures are built on first use: threads racing to the first query all get the
  // answers of a distance field and a ray caster built separately on the same mesh (both are
  // deterministic, so exactly).
  const TriangleMesh mesh = Tessellate(Primitive{Sphere{0.04}}, 24);
  const MeshDistanceField field(mesh);
  const MeshRayCaster caster(mesh);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 0.05);
  std::vector<Eigen::Vector3d> points(64);
  for (auto& p : points) p = Eigen::Vector3d(n(rng), n(rng), n(rng));
  const ObjectModel object = ObjectModel::FromMesh(mesh, "sphere");
  std::vector<std::vector<double>> distances(4), hits(4);
  std::vector<std::thread> pool;
  for (int k = 0; k < 4; ++k) {
    pool.emplace_back([&, k] {
      for (const auto& p : points) {
        distances[k].push_back(object.SignedDistance(p).distance);
        const auto hit = object.CastRay(p + Eigen::Vector3d(0.3, 0, 0), -Eigen::Vector3d::UnitX());
        hits[k].push_back(hit ? hit->t : -1.0);
      }
    });
  }
  for (auto& t : pool) t.join();
  for (int k = 0; k < 4; ++k) {
    for (size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ(distances[k][i], field.SignedDistance(points[i]).distance);
      const auto hit =
          caster.CastRay(points[i] + Eigen::Vector3d(0.3, 0, 0), -Eigen::Vector3d::UnitX());
      EXPECT_EQ(hits[k][i], hit ? hit->t : -1.0);
    }
  }
  EXPECT_EQ(&object.distance_field(), &ObjectModel(object).distance_field());
}

TEST(ObjectModelTest, PrincipalAxesOfABox) {
  std::mt19937_64 rng(4);
  const Primitive box = Placed(Box{Eigen::Vector3d(0.05, 0.1, 0.2)}, rng);
  const Eigen::Matrix3d R = box.X_OP.linear();
  for (const ObjectModel& o :
       {ObjectModel::FromPrimitive(box, "p"), ObjectModel::FromMesh(Tessellate(box), "m")}) {
    const Eigen::Matrix3d A = o.principal_axes();
    // Smallest moment about the longest edge (local z), largest about the shortest (local x).
    EXPECT_GT(std::abs(A.col(0).dot(R.col(2))), 1 - 1e-9);
    EXPECT_GT(std::abs(A.col(2).dot(R.col(0))), 1 - 1e-9);
    EXPECT_NEAR(A.determinant(), 1, 1e-12);
    const double V = 0.05 * 0.1 * 0.2;
    EXPECT_NEAR(o.principal_moments()[0], V / 12 * (0.05 * 0.05 + 0.1 * 0.1), 1e-12 * V);
  }
}

TEST(ObjectModelTest, InsideOutClosedMeshIsFlipped) {
  Primitive p;
  p.shape = Sphere{0.05};
  TriangleMesh m = Tessellate(p, 16);
  m.triangles.row(1).swap(m.triangles.row(2));
  const ObjectModel o = ObjectModel::FromMesh(m, "inverted");
  EXPECT_GT(o.volume(), 0);
  EXPECT_LT(o.SignedDistance(Eigen::Vector3d::Zero()).distance, 0);
  ASSERT_FALSE(o.report().warnings.empty());
  EXPECT_NE(o.report().warnings.back().find("flipped"), std::string::npos);
}

// A loaded object's ray caster and distance field reuse the analysis' edge groups and triangle
// tree; they must answer exactly as structures built afresh on the object's final mesh, also
// when the loader's mesh was inside out (flipped after the analysis: its edges are regrouped).
TEST(ObjectModelTest, StructuresReusingTheAnalysisAnswerAsFreshOnes) {
  // The cup: two shells, concave where the handle meets the body.
  TriangleMesh inverted = MakeCup();
  inverted.triangles.row(1).swap(inverted.triangles.row(2));
  for (const ObjectModel& o :
       {LoadObject("013_apple"), ObjectModel::FromMesh(inverted, "inverted")}) {
    const MeshDistanceField field(o.mesh());
    const MeshRayCaster caster(o.mesh());
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n(0.0, 0.05);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p = o.center() + Eigen::Vector3d(n(rng), n(rng), n(rng));
      const SignedDistanceResult a = o.SignedDistance(p), b = field.SignedDistance(p);
      ASSERT_EQ(a.distance, b.distance) << o.source() << " at " << p.transpose();
      EXPECT_EQ(a.gradient, b.gradient);
      EXPECT_EQ(a.closest_point, b.closest_point);
      const Eigen::Vector3d dir(n(rng), n(rng), n(rng));
      const auto ha = o.CastRay(p, dir), hb = caster.CastRay(p, dir);
      ASSERT_EQ(ha.has_value(), hb.has_value());
      if (ha) {
        EXPECT_EQ(ha->t, hb->t);
        EXPECT_EQ(ha->smooth_normal, hb->smooth_normal);
      }
    }
  }
}

TEST(LoadObjectTest, SpecsProceduralNamesAndFiles) {
  EXPECT_TRUE(LoadObject("cylinder:0.03,0.12").analytic().has_value());
  EXPECT_EQ(LoadObject("cup").source(), "cup");
  EXPECT_TRUE(LoadObject("flask").report().watertight);
  const ObjectModel a = LoadObject("013_apple");
  const ObjectModel b = LoadObject("apple");
  const ObjectModel c = LoadObject(testing::YcbPath("013_apple"));
  EXPECT_EQ(a.mesh().num_triangles(), 16384);
  EXPECT_EQ(a.center(), c.center());
  EXPECT_EQ(b.center(), c.center());
  EXPECT_TRUE(a.solid());
  const ObjectModel copy = a;  // copies share the immutable model
  EXPECT_EQ(&copy.mesh(), &a.mesh());
  try {
    LoadObject("no_such_object");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_object"), std::string::npos);
  }
  EXPECT_THROW(LoadObject("box:0.06,abc"), std::invalid_argument);
  MeshLoadOptions scaled;
  scaled.scale = 2;
  EXPECT_THROW(LoadObject("sphere:0.05", scaled), std::invalid_argument);
  EXPECT_THROW(LoadObject("cup", scaled), std::invalid_argument);
  EXPECT_THROW(LoadObject("/nonexistent/x.obj"), std::invalid_argument);
  // An explicit scale multiplies the coordinates (and disables the unit check).
  MeshLoadOptions grow;
  grow.scale = 1000;
  EXPECT_NEAR(LoadObject("058_golf_ball", grow).torque_scale(),
              1000 * LoadObject("058_golf_ball").torque_scale(), 1e-9);
}

}  // namespace
}  // namespace trigrasp::meshes

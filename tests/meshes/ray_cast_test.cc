// Embree ray casting: against exact primitives, brute force on a YCB scan, normals, threads.
#include "meshes/ray_cast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "meshes/signed_distance.h"
#include "tests/meshes/test_util.h"

namespace trigrasp::meshes {
namespace {

// Independent reference: Moller-Trumbore over every triangle (double precision).
std::optional<double> BruteForceFirstHit(const TriangleMesh& m, const Eigen::Vector3d& o,
                                         const Eigen::Vector3d& d) {
  std::optional<double> best;
  for (int t = 0; t < m.num_triangles(); ++t) {
    const Eigen::Vector3d a = m.vertices.col(m.triangles(0, t));
    const Eigen::Vector3d e1 = Eigen::Vector3d(m.vertices.col(m.triangles(1, t))) - a;
    const Eigen::Vector3d e2 = Eigen::Vector3d(m.vertices.col(m.triangles(2, t))) - a;
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) continue;
    const Eigen::Vector3d s = o - a;
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double tt = e2.dot(q) / det;
    if (tt >= 0 && (!best || tt < *best)) best = tt;
  }
  return best;
}

TEST(MeshRayCasterTest, ExactOnABoxTessellation) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  Primitive box;
  box.shape = Box{Eigen::Vector3d(0.1, 0.06, 0.04)};
  box.X_OP = testing::RandomPose(rng);
  const TriangleMesh mesh = Tessellate(box);
  const MeshRayCaster caster(mesh);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d dir(n(rng), n(rng), n(rng));
    const Eigen::Vector3d target =
        box.X_OP * Eigen::Vector3d(0.04 * n(rng), 0.02 * n(rng), 0.01 * n(rng));
    const Eigen::Vector3d origin = target - 0.4 * dir.normalized();
    const auto exact = IntersectRay(box, origin, dir);
    const auto hit = caster.CastRay(origin, dir);
    ASSERT_EQ(exact.has_value(), hit.has_value());
    if (!hit) continue;
    // The tessellation is the exact surface and the hit is refined in double precision against
    // the triangle's plane: agreement to round-off (1e-12 m at 0.5 m).
    EXPECT_NEAR(hit->t, exact->t, 1e-12);
    EXPECT_LT((hit->p_OH - exact->p_OH).norm(), 1e-12);
    EXPECT_GT(hit->face_normal.dot(exact->face_normal), 1 - 1e-12);
    // Faces meet at 90 degrees > the crease angle: smooth normals stay the face normals.
    EXPECT_GT(hit->smooth_normal.dot(exact->face_normal), 1 - 1e-12);
    // Barycentrics reproduce the hit point.
    const Eigen::Vector3i tri = mesh.triangles.col(hit->triangle);
    const Eigen::Vector3d p = (1 - hit->barycentric.sum()) * mesh.vertices.col(tri[0]) +
                              hit->barycentric.x() * mesh.vertices.col(tri[1]) +
                              hit->barycentric.y() * mesh.vertices.col(tri[2]);
    EXPECT_LT((p - hit->p_OH).norm(), 1e-12);
  }
}

TEST(MeshRayCasterTest, SmoothNormalsOnATessellatedSphere) {
  constexpr int kN = 64;
  const double r = 0.05;
  Primitive sphere;
  sphere.shape = Sphere{r};
  const MeshRayCaster caster(Tessellate(sphere, kN));
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  double worst_face = 0, worst_smooth = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const auto hit = caster.CastRay(-0.3 * dir, dir);  // aimed at the centre
    ASSERT_TRUE(hit);
    // Facets lie within r (1 - cos(sqrt(2) pi / n)) = 1.2e-4 m inside the sphere.
    EXPECT_GE(hit->t, 0.3 - r - 1e-12);
    EXPECT_LE(hit->t, 0.3 - r + r * (1 - std::cos(std::sqrt(2.0) * M_PI / kN)));
    const Eigen::Vector3d exact = hit->p_OH.normalized();
    worst_face = std::max(worst_face, std::acos(std::min(1.0, hit->face_normal.dot(exact))));
    worst_smooth = std::max(worst_smooth, std::acos(std::min(1.0, hit->smooth_normal.dot(exact))));
  }
  // A face normal is off by up to the facet's angular radius sqrt(2) pi / n = 0.069 rad; the
  // interpolated normal is exact at vertices and much closer inside (it must beat the face).
  EXPECT_LE(worst_face, std::sqrt(2.0) * M_PI / kN);
  EXPECT_LT(worst_smooth, 0.5 * worst_face);
}

TEST(MeshRayCasterTest, AreaWeightedCornerNormals) {
  // Two triangles sharing the edge v0-v1 (along x), tilted by +-20 degrees about x, areas 1:3.
  const double a = 20.0 * M_PI / 180;
  TriangleMesh m;
  m.vertices.resize(3, 4);
  m.vertices << 0, 0.1, 0.05, 0.05,                   //
      0, 0, 0.02 * std::cos(a), -0.06 * std::cos(a),  //
      0, 0, 0.02 * std::sin(a), 0.06 * std::sin(a);
  m.triangles.resize(3, 2);
  m.triangles << 0, 1, 1, 0, 2, 3;
  const MeshRayCaster caster(m);
  const Eigen::Vector3d n0 = caster.FaceNormal(0), n1 = caster.FaceNormal(1);
  ASSERT_NEAR(n0.dot(n1), std::cos(2 * a), 1e-12);  // 40 degrees apart: below the crease angle
  // At the shared vertex 0 (barycentric (0, 0) of triangle 0): area-weighted mean, 1:3.
  const Eigen::Vector3d expected = (1 * n0 + 3 * n1).normalized();
  EXPECT_TRUE(caster.SmoothNormal(0, Eigen::Vector2d(0, 0)).isApprox(expected, 1e-12));
  // At the unshared vertex 2 of triangle 0: its own face normal.
  EXPECT_TRUE(caster.SmoothNormal(0, Eigen::Vector2d(0, 1)).isApprox(n0, 1e-12));
}

TEST(MeshRayCasterTest, MatchesBruteForceOnAYcbScan) {
  const TriangleMesh mesh = LoadMesh(testing::YcbPath("013_apple"));
  const MeshRayCaster caster(mesh);
  const MeshDistanceField field(mesh);
  const Eigen::Vector3d c = MeshBounds(mesh).center();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d origin = c - 0.2 * dir + 0.01 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const auto hit = caster.CastRay(origin, dir);
    const auto brute = BruteForceFirstHit(mesh, origin, dir);
    ASSERT_EQ(hit.has_value(), brute.has_value());
    if (!hit) continue;
    EXPECT_NEAR(hit->t, *brute, 1e-9);  // double-precision refinement on the same triangle
    // The hit lies on the surface for the independent distance field too.
    EXPECT_LT(std::abs(field.SignedDistance(hit->p_OH).distance), 1e-9);
  }
}

// Rays aimed exactly at points of shared edges, or at vertices (float-rounded, so they pass
// within ~1e-8 m of the edge or vertex), crossing every triangle there transversally, must hit at
// or before that point: none may slip through the crack between the triangles. With Embree's
// default traversal alone (no parity check, no robust pass) 3-11 % of the edge rays from outside
// and 0.5-4 % of those from inside slip through on the closed meshes below, and Embree's robust
// traversal alone lets 0.2-0.4 % of the vertex rays through (both checked while writing this
// test), so the zero counts are a real check. Edge points within 1 % of a vertex are left to the
// vertex rays. Vertex rays from inside, or into an open mesh, are not covered: there a slip
// cannot be told from a hit.
enum class Aim { kEdge, kVertex };

int CountLeaks(const MeshRayCaster& caster, Aim aim, bool from_inside, int rays,
               std::mt19937_64* rng) {
  const TriangleMesh& m = caster.mesh();
  std::map<std::pair<int, int>, int> by_edge;  // directed edge -> its triangle
  std::vector<std::vector<int>> fan(m.num_vertices());
  for (int t = 0; t < m.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      by_edge[{m.triangles(k, t), m.triangles((k + 1) % 3, t)}] = t;
      fan[m.triangles(k, t)].push_back(t);
    }
  }
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> s01(0.01, 0.99);
  int leaks = 0, cast = 0;
  std::vector<int> faces;
  while (cast < rays) {
    const int t = static_cast<int>((*rng)() % m.num_triangles());
    const int k = static_cast<int>((*rng)() % 3);
    const int a = m.triangles(k, t), b = m.triangles((k + 1) % 3, t);
    Eigen::Vector3d target = m.vertices.col(a);
    if (aim == Aim::kEdge) {
      const auto other = by_edge.find({b, a});
      if (other == by_edge.end()) continue;  // a boundary or sliver-crack edge
      faces = {t, other->second};
      target += s01(*rng) * (Eigen::Vector3d(m.vertices.col(b)) - target);
    } else {
      faces = fan[a];
      bool closed_fan = true;  // every edge at `a` shared (not at the open box's hole)
      for (int f : faces) {
        for (int j = 0; j < 3; ++j) {
          const int u = m.triangles(j, f), v = m.triangles((j + 1) % 3, f);
          if ((u == a || v == a) && by_edge.count({v, u}) == 0) closed_fan = false;
        }
      }
      if (!closed_fan) continue;
    }
    Eigen::Vector3d inward = Eigen::Vector3d::Zero();
    for (int f : faces) inward -= caster.FaceNormal(f);
    Eigen::Vector3d d =
        (inward.normalized() + 0.5 * Eigen::Vector3d(n(*rng), n(*rng), n(*rng))).normalized();
    if (from_inside) d = -d;
    // Transversal through every triangle there (20 % of the direction along each normal).
    const double sign = from_inside ? 1 : -1;
    bool transversal = true;
    for (int f : faces) transversal = transversal && sign * d.dot(caster.FaceNormal(f)) > 0.2;
    if (!transversal) continue;
    // From outside: 0.5 m away (outside the bounding box). From inside: 0.1 mm under the surface.
    const double reach = from_inside ? 1e-4 : 0.5;
    const auto hit = caster.CastRay(target - reach * d, d);
    ++cast;
    // At or before the target; 1e-9 m covers the double refinement on a neighbouring plane.
    if (!hit || hit->t > reach + 1e-9) ++leaks;
  }
  return leaks;
}

TEST(MeshRayCasterTest, RaysThroughEdgesAndVerticesDoNotSlipThrough) {
  std::mt19937_64 rng(5);
  // Closed scans (025_mug also self-intersects; 024_bowl and 025_mug have zero-area slivers
  // dropped at load), a closed box tessellation, and an open one (a triangle removed).
  std::vector<std::pair<std::string, MeshRayCaster>> casters;
  for (const char* name : {"013_apple", "024_bowl", "025_mug"}) {
    casters.emplace_back(name, LoadObject(name).ray_caster());
  }
  Primitive box;
  box.shape = Box{Eigen::Vector3d(0.1, 0.06, 0.04)};
  box.X_OP = testing::RandomPose(rng);
  TriangleMesh closed_box = Tessellate(box, 8);
  casters.emplace_back("box", MeshRayCaster(closed_box));
  TriangleMesh open_box = closed_box;
  open_box.triangles.conservativeResize(3, open_box.num_triangles() - 1);
  casters.emplace_back("open box", MeshRayCaster(open_box));
  for (const auto& [name, caster] : casters) {
    EXPECT_EQ(CountLeaks(caster, Aim::kEdge, false, 5000, &rng), 0) << name << ", edges, outside";
    EXPECT_EQ(CountLeaks(caster, Aim::kEdge, true, 5000, &rng), 0) << name << ", edges, inside";
    // An open mesh has no parity to detect a slip with: its vertex rays get Embree's robust
    // traversal as is (0.8 % of them slip through on the open box).
    if (name != "open box") {
      EXPECT_EQ(CountLeaks(caster, Aim::kVertex, false, 5000, &rng), 0) << name << ", vertices";
    }
  }
}

TEST(MeshRayCasterTest, RayLengthLimitOnAClosedScan) {
  // The fast first pass on closed meshes ignores t_max; the limit must still apply exactly.
  const ObjectModel apple = LoadObject("013_apple");
  const MeshRayCaster& caster = apple.ray_caster();
  std::mt19937_64 rng(6);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d origin = apple.center() - 0.3 * dir;
    const auto full = caster.CastRay(origin, dir);
    ASSERT_TRUE(full);  // aimed at the centre of a closed scan
    EXPECT_FALSE(caster.CastRay(origin, dir, full->t * (1 - 1e-5)));
    const auto limited = caster.CastRay(origin, dir, full->t * (1 + 1e-5));
    ASSERT_TRUE(limited);
    EXPECT_EQ(limited->t, full->t);  // same triangle, same refinement
    EXPECT_EQ(limited->triangle, full->triangle);
  }
}

TEST(MeshRayCasterTest, MissesLimitsAndBadDirections) {
  Primitive s;
  s.shape = Sphere{0.05};
  const MeshRayCaster caster(Tessellate(s));
  const Eigen::Vector3d o(0.2, 0, 0);
  EXPECT_FALSE(caster.CastRay(o, Eigen::Vector3d::UnitX()));
  EXPECT_FALSE(caster.CastRay(o, -Eigen::Vector3d::UnitX(), 0.1));
  EXPECT_TRUE(caster.CastRay(o, -Eigen::Vector3d::UnitX(), 0.16));
  EXPECT_FALSE(caster.CastRay(o, Eigen::Vector3d::Zero()));
  EXPECT_FALSE(caster.CastRay(o, Eigen::Vector3d(NAN, 0, 0)));
  TriangleMesh empty;
  EXPECT_THROW(MeshRayCaster bad(empty), std::invalid_argument);
}

TEST(MeshRayCasterTest, ConcurrentQueriesMatchSequential) {
  const MeshRayCaster caster(LoadMesh(testing::YcbPath("025_mug")));
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Vector3d> dirs(4000);
  for (auto& d : dirs) d = Eigen::Vector3d(n(rng), n(rng), n(rng));
  const Eigen::Vector3d c = MeshBounds(caster.mesh()).center();
  auto run = [&](int begin, int end, std::vector<double>* out) {
    for (int i = begin; i < end; ++i) {
      const auto h = caster.CastRay(c - 0.3 * dirs[i].normalized(), dirs[i]);
      (*out)[i] = h ? h->t : -1;
    }
  };
  std::vector<double> seq(dirs.size()), par(dirs.size());
  run(0, static_cast<int>(dirs.size()), &seq);
  std::thread t1(run, 0, 2000, &par), t2(run, 2000, 4000, &par);
  t1.join();
  t2.join();
  EXPECT_EQ(seq, par);  // bit-identical: no shared mutable state
}

}  // namespace
}  // namespace trigrasp::meshes

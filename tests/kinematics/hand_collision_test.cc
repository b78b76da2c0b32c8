#include "kinematics/hand_collision.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::kinematics {
namespace {

// A wide box object whose top face is z = 0 (object frame), and a hand pose above it: the hand
// is flipped (approach -z) so its fingers point down at the box.
meshes::ObjectModel TableBox() {
  meshes::Primitive p{meshes::Box{Eigen::Vector3d(0.6, 0.6, 0.2)}, Eigen::Isometry3d::Identity()};
  p.X_OP.translation() = Eigen::Vector3d(0, 0, -0.1);
  return meshes::ObjectModel::FromPrimitive(p, "box");
}

Eigen::Isometry3d HandAbove(double height) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).matrix();
  X.translation() = Eigen::Vector3d(0.01, -0.02, height);
  return X;
}

// For a half-space, the closest point of a convex hull is one of its vertices, and the hull's
// vertices are among the distance samples, so the sample minimum against the (exact) box signed
// distance equals the table-plane height of the hull: two independent code paths (box SDF vs
// plane), equal to rounding. Separated (+2 cm) and penetrating (-4 mm, less than any depth to
// another box face) cases.
TEST(HandCollision, ObjectDistanceOfABoxFaceEqualsTableHeight) {
  const HandModel m = LoadHand("barrett8");
  const meshes::ObjectModel box = TableBox();
  HandData d(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(8);
  q[m.JointIndex("bh_j12_joint")] = 0.6;
  q[m.JointIndex("bh_j32_joint")] = 1.2;
  q[m.JointIndex("bh_j33_joint")] = 0.5;
  ForwardKinematics(m, q, &d);
  HandObjectOptions options;
  options.cutoff_m = 1.0;  // query every link's samples
  std::vector<LinkDistance> object_d, table_d;
  // Lowest point of the hand in its own frame (largest z of any hull vertex, as it is flipped).
  double top = -1;
  for (const Link& link : m.links()) {
    if (link.hull.empty()) continue;
    const int i = m.LinkIndex(link.name);
    top = std::max(top, (d.X_HL[i] * link.hull.vertices).row(2).maxCoeff());
  }
  for (double clearance : {0.02, -0.004}) {
    const Eigen::Isometry3d X = HandAbove(top + clearance);
    HandObjectDistances(m, d, X, box, options, &object_d);
    HandTableDistances(m, d, X, 0.0, &table_d);
    ASSERT_EQ(object_d.size(), table_d.size());
    double min_obj = 1e9, min_table = 1e9;
    for (size_t k = 0; k < object_d.size(); ++k) {
      EXPECT_EQ(object_d[k].link, table_d[k].link);
      // Links far above the 0.2 m-thick box see its top face too (|x|,|y| < 0.3).
      EXPECT_NEAR(object_d[k].distance, table_d[k].distance, 1e-12)
          << m.link(object_d[k].link).name;
      min_obj = std::min(min_obj, object_d[k].distance);
      min_table = std::min(min_table, table_d[k].distance);
    }
    EXPECT_NEAR(min_obj, clearance, 1e-12);
    EXPECT_NEAR(min_table, clearance, 1e-12);
  }
}

// Table distances against the raw collision-mesh vertices (the hull's lowest vertex is the mesh's
// lowest vertex).
TEST(HandCollision, TableDistanceMatchesRawMeshVertices) {
  const HandModel m = LoadHand("bh282");
  HandData d(m);
  std::mt19937_64 rng(3);
  Eigen::VectorXd q(4);
  for (int i = 0; i < 4; ++i) {
    q[i] = std::uniform_real_distribution<double>(m.q_lower()[i], m.q_upper()[i])(rng);
  }
  ForwardKinematics(m, q, &d);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  X.translation() = Eigen::Vector3d(0.0, 0.1, 0.2);
  std::vector<LinkDistance> table;
  HandTableDistances(m, d, X, 0.05, &table);
  for (const LinkDistance& t : table) {
    const Link& link = m.link(t.link);
    const Eigen::Matrix3Xd v =
        X * d.X_HL[t.link] * link.X_LV * meshes::LoadMeshVertices(link.visual_mesh);
    EXPECT_NEAR(t.distance, v.row(2).minCoeff() - 0.05, 1e-12) << link.name;
    EXPECT_NEAR(t.p_link.z() - t.p_other.z(), t.distance, 1e-15);
  }
}

// Central differences (h = 1e-6) of distance_of_witness(data, X_OH) in every dof of q and every
// wrist-twist component against the analytic gradients g_q, g_xi at (q, X); `what` names the case.
template <typename DistanceOfWitness>
void ExpectGradientMatchesCentralDifferences(const HandModel& m, const Eigen::VectorXd& q,
                                             const Eigen::Isometry3d& X, const DofGradient& g_q,
                                             const Eigen::Matrix<double, 1, 6>& g_xi,
                                             const DistanceOfWitness& distance_of_witness,
                                             const std::string& what) {
  const double h = 1e-6;
  HandData d(m), dp(m);
  ForwardKinematics(m, q, &d, FkLevel::kPoses);
  for (int i = 0; i < m.num_dofs(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    ForwardKinematics(m, qp, &dp, FkLevel::kPoses);
    const double fp = distance_of_witness(dp, X);
    ForwardKinematics(m, qm, &dp, FkLevel::kPoses);
    const double fm = distance_of_witness(dp, X);
    EXPECT_NEAR(g_q[i], (fp - fm) / (2 * h), 1e-6) << what << " dof " << i;
  }
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> xi = Eigen::Matrix<double, 6, 1>::Zero();
    xi[k] = h;
    const double fp = distance_of_witness(d, ApplyWristTwist(X, xi));
    const double fm = distance_of_witness(d, ApplyWristTwist(X, -xi));
    EXPECT_NEAR(g_xi[k], (fp - fm) / (2 * h), 1e-6) << what << " xi " << k;
  }
}

// Gradients of an object distance vs central differences of the same witness (h = 1e-6; the
// witness vertex does not change for such a small step, so the distance is smooth there and the
// error is round-off ~1e-16 / 1e-6).
TEST(HandCollision, ObjectDistanceGradientMatchesFiniteDifferences) {
  const HandModel m = LoadHand("barrett8");
  meshes::Primitive sphere{meshes::Sphere{0.04}, Eigen::Isometry3d::Identity()};
  const meshes::ObjectModel object = meshes::ObjectModel::FromPrimitive(sphere, "sphere");
  HandData d(m);
  Eigen::VectorXd q = 0.4 * (m.q_lower() + m.q_upper());
  ForwardKinematics(m, q, &d);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.01, 0.02, -0.12);
  HandObjectOptions options;
  options.cutoff_m = 1.0;
  std::vector<LinkDistance> dist;
  HandObjectDistances(m, d, X, object, options, &dist);
  for (const LinkDistance& ld : dist) {
    DofGradient g_q;
    Eigen::Matrix<double, 1, 6> g_xi;
    ObjectDistanceGradient(m, d, X, ld, &g_q, &g_xi);
    auto distance_of_witness = [&](const HandData& data, const Eigen::Isometry3d& Xo) {
      return object.SignedDistance(Xo * data.X_HL[ld.link] * ld.p_L).distance;
    };
    ExpectGradientMatchesCentralDifferences(m, q, X, g_q, g_xi, distance_of_witness,
                                            m.link(ld.link).name);
  }
}

// A barrett8 configuration (joints uniform in the upper half of their range, FK into *d) and a
// random hand pose whose origin lies within `spread` of `centre` (per axis).
Eigen::Isometry3d RandomHandPose(const HandModel& m, const Eigen::Vector3d& centre, double spread,
                                 std::mt19937_64& rng, HandData* d) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd q(8);
  for (int i = 0; i < 8; ++i) q[i] = 0.5 * (u(rng) + 1) * m.q_upper()[i];
  ForwardKinematics(m, q, d);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::AngleAxisd(M_PI * u(rng), Eigen::Vector3d(u(rng), u(rng), 1).normalized()).matrix();
  X.translation() = centre + spread * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

// Exact minimum over a link's hull samples of the exact signed distance, and minus the depth of
// every object vertex inside the hull (the definition HandObjectDistances resolves).
// (*vertices_inside, if given, counts the object vertices inside the hull.)
double BruteForceLinkDistance(const HandModel& m, const HandData& d, const Eigen::Isometry3d& X,
                              const meshes::ObjectModel& object, int link,
                              int* vertices_inside = nullptr) {
  const LinkHull& hull = m.link(link).hull;
  const Eigen::Matrix3Xd p = X * d.X_HL[link] * hull.samples;
  double brute = std::numeric_limits<double>::infinity();
  for (int s = 0; s < p.cols(); ++s)
    brute = std::min(brute, object.SignedDistance(p.col(s)).distance);
  const Eigen::Isometry3d X_LO = (X * d.X_HL[link]).inverse();
  for (int v = 0; v < object.mesh().num_vertices(); ++v) {
    const Eigen::Vector3d p_L = X_LO * object.mesh().vertices.col(v);
    double depth = std::numeric_limits<double>::infinity();
    for (int f = 0; f < hull.planes.cols(); ++f)
      depth = std::min(depth, -(hull.planes.col(f).head<3>().dot(p_L) + hull.planes(3, f)));
    if (depth > 0) {
      brute = std::min(brute, -depth);
      if (vertices_inside != nullptr) ++*vertices_inside;
    }
  }
  return brute;
}

// The grouped, pruned sample search returns exactly the brute-force minimum over all samples
// (pruning uses the 1-Lipschitz bound of the signed distance) and over minus the depth of every
// scan vertex inside the hull (tree-pruned in the library, all vertices and planes here), on a
// YCB scan for random hand poses near it.
TEST(HandCollision, PrunedObjectDistanceEqualsBruteForce) {
  const HandModel m = LoadHand("barrett8");
  const meshes::ObjectModel can = meshes::LoadObject(std::string(TRIGRASP_SOURCE_DIR) +
                                                     "/meshes/data/ycb/005_tomato_soup_can.obj");
  HandData d(m);
  std::mt19937_64 rng(9);
  HandObjectOptions options;
  options.cutoff_m = 1.0;
  std::vector<LinkDistance> out;
  int vertices_inside = 0;
  for (int t = 0; t < 4; ++t) {
    const Eigen::Isometry3d X = RandomHandPose(m, can.center(), 0.08, rng, &d);
    HandObjectDistances(m, d, X, can, options, &out);
    for (const LinkDistance& ld : out) {
      const double brute = BruteForceLinkDistance(m, d, X, can, ld.link, &vertices_inside);
      EXPECT_NEAR(ld.distance, brute, 1e-15) << m.link(ld.link).name;
    }
  }
  EXPECT_GT(vertices_inside, 0);  // the poses do put scan vertices inside some hull
}

// With small cutoffs (closing, acceptance) the far samples and spheres are searched only to the
// relative tolerance. A link within the cutoff, and not deeper than the band, still gets the exact
// brute-force minimum; a deeper one at most overstates its depth by the tolerance; a farther one
// is reported farther than the cutoff. Random barrett8 poses around a bowl (thin walls) and a can.
TEST(HandCollision, BandedObjectDistanceIsExactWithinTheCutoff) {
  const HandModel m = LoadHand("barrett8");
  HandData d(m);
  std::mt19937_64 rng(10);
  std::vector<LinkDistance> out;
  int exact = 0, deep = 0, far = 0;
  for (const char* name : {"024_bowl", "005_tomato_soup_can"}) {
    const meshes::ObjectModel object =
        meshes::LoadObject(std::string(TRIGRASP_SOURCE_DIR) + "/meshes/data/ycb/" + name + ".obj");
    for (const double cutoff : {0.001, 0.0, -0.001}) {
      HandObjectOptions options;
      options.cutoff_m = cutoff;
      const double band =
          (1 + options.relative_tolerance) * std::max(options.exact_band_m, std::abs(cutoff));
      for (int t = 0; t < 8; ++t) {
        const Eigen::Isometry3d X = RandomHandPose(m, object.center(), 0.07, rng, &d);
        HandObjectDistances(m, d, X, object, options, &out);
        for (const LinkDistance& ld : out) {
          const double brute = BruteForceLinkDistance(m, d, X, object, ld.link);
          if (brute > cutoff) {
            EXPECT_GT(ld.distance, cutoff) << name << " " << m.link(ld.link).name;
            ++far;
          } else if (brute > -band) {
            EXPECT_EQ(ld.distance, brute) << name << " " << m.link(ld.link).name;
            ++exact;
          } else {
            // A different triangle at the same distance may round the other way: 1e-15.
            EXPECT_LE(ld.distance, brute + 1e-15) << name << " " << m.link(ld.link).name;
            EXPECT_GE(ld.distance, (1 + options.relative_tolerance) * brute - 1e-15);
            ++deep;
          }
        }
      }
    }
  }
  EXPECT_GT(exact, 5);  // every regime was seen
  HandObjectOptions bad;
  bad.relative_tolerance = -1;  // would divide by zero
  const meshes::ObjectModel can = meshes::LoadObject("cylinder:0.03,0.1");
  EXPECT_THROW(HandObjectDistances(m, d, Eigen::Isometry3d::Identity(), can, bad, &out),
               std::invalid_argument);
  EXPECT_GT(deep, 5);
  EXPECT_GT(far, 50);
}

// A needle (1 x 1 mm, 5 cm long) poked 2 mm deep into the middle of a fingertip hull's largest
// face, along the face normal. The hull samples are ~6 mm apart, so they can all lie outside the
// needle; the needle's tip corners are inside at depth exactly 2 mm (their distance to that face,
// the nearest one, checked below). The reported distance is -2 mm with the tip as witness, and
// its gradient matches central differences of the same witness's depth behind the same face.
TEST(HandCollision, ThinFeatureBetweenSamplesIsFoundByItsVertices) {
  const HandModel m = LoadHand("barrett8");
  HandData d(m);
  const Eigen::VectorXd q = 0.4 * (m.q_lower() + m.q_upper());
  ForwardKinematics(m, q, &d);
  const Eigen::Isometry3d X = HandAbove(0.3);
  const int link = m.LinkIndex("bh_finger_13_link");
  const LinkHull& hull = m.link(link).hull;
  int face = 0;
  double area = 0;
  for (int t = 0; t < hull.triangles.cols(); ++t) {
    const Eigen::Vector3d a = hull.vertices.col(hull.triangles(0, t)),
                          b = hull.vertices.col(hull.triangles(1, t)),
                          c = hull.vertices.col(hull.triangles(2, t));
    if ((b - a).cross(c - a).norm() > area) area = (b - a).cross(c - a).norm(), face = t;
  }
  Eigen::Vector3d centroid_L = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) centroid_L += hull.vertices.col(hull.triangles(k, face)) / 3;
  const Eigen::Vector3d a = hull.vertices.col(hull.triangles(0, face)),
                        b = hull.vertices.col(hull.triangles(1, face)),
                        c = hull.vertices.col(hull.triangles(2, face));
  const Eigen::Vector3d n_L = (b - a).cross(c - a).normalized();
  const double depth = 0.002, length = 0.05, width = 0.001;
  const Eigen::Isometry3d X_OL = X * d.X_HL[link];
  // The needle's axis is the face normal; its tip is `depth` behind the face.
  meshes::Primitive needle{meshes::Box{Eigen::Vector3d(width, width, length)},
                           Eigen::Isometry3d::Identity()};
  needle.X_OP.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), X_OL.linear() * n_L)
          .toRotationMatrix();
  needle.X_OP.translation() =
      X_OL * (centroid_L - depth * n_L) + needle.X_OP.linear().col(2) * (length / 2);
  const meshes::ObjectModel object = meshes::ObjectModel::FromPrimitive(needle, "needle");
  // Precondition: the tip corners are nearer to this face than to any other plane of the hull.
  const Eigen::Isometry3d X_LO = X_OL.inverse();
  for (int v = 0; v < object.mesh().num_vertices(); ++v) {
    const Eigen::Vector3d p_L = X_LO * object.mesh().vertices.col(v);
    if (std::abs(n_L.dot(p_L - centroid_L) + depth) > 1e-9) continue;  // not a tip corner
    for (int f = 0; f < hull.planes.cols(); ++f) {
      ASSERT_GE(-(hull.planes.col(f).head<3>().dot(p_L) + hull.planes(3, f)), depth - 1e-12);
    }
  }
  HandObjectOptions options;
  options.cutoff_m = 1.0;
  std::vector<LinkDistance> out;
  HandObjectDistances(m, d, X, object, options, &out);
  const LinkDistance* ld = nullptr;
  for (const LinkDistance& x : out) {
    if (x.link == link) ld = &x;
  }
  ASSERT_NE(ld, nullptr);
  EXPECT_NEAR(ld->distance, -depth, 1e-12);
  EXPECT_NEAR(n_L.dot(X_LO * ld->p_other - centroid_L), -depth, 1e-12);  // a tip corner
  EXPECT_NEAR(n_L.dot(ld->p_L - centroid_L), 0, 1e-12);                  // on the face
  EXPECT_NEAR((X_OL * ld->p_L - ld->p_link).norm(), 0, 1e-12);
  // Gradient: the depth of the fixed witness vertex behind the face moving with the link.
  DofGradient g_q;
  Eigen::Matrix<double, 1, 6> g_xi;
  ObjectDistanceGradient(m, d, X, *ld, &g_q, &g_xi);
  auto distance_of_witness = [&](const HandData& data, const Eigen::Isometry3d& Xo) {
    return n_L.dot((Xo * data.X_HL[link]).inverse() * ld->p_other - centroid_L);
  };
  ExpectGradientMatchesCentralDifferences(m, q, X, g_q, g_xi, distance_of_witness, "needle");
}

// A hand built so finger-finger distances are known in closed form: F1 is a 0.06 x 0.01 x 0.01
// box on a prismatic joint that slides it towards F2 (axis -y) from y = +0.02; F2 is the same box
// at y = -0.02. The y-gap is 0.04 - 0.01 - s = 0.03 - s, and the boxes overlap fully in x and z,
// so the signed distance is 0.03 - s (penetration depth s - 0.03 for s in (0.03, 0.035]).
constexpr char kSliderUrdf[] = R"(<?xml version="1.0"?>
<robot name="slider">
  <link name="palm"><collision><origin xyz="0 0 -0.05"/><geometry><box size="0.02 0.02 0.02"/></geometry></collision></link>
  <link name="f1"><collision><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.01 0.01"/></geometry></collision></link>
  <link name="f2"><collision><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.01 0.01"/></geometry></collision></link>
  <link name="f3"><collision><origin xyz="0 0 0.2"/><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <joint name="slide" type="prismatic"><parent link="palm"/><child link="f1"/>
    <origin xyz="0 0.02 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.035" effort="1" velocity="1"/></joint>
  <joint name="turn" type="revolute"><parent link="palm"/><child link="f2"/>
    <origin xyz="0 -0.02 0"/><axis xyz="0 1 0"/><limit lower="-0.1" upper="0.1" effort="1" velocity="1"/></joint>
  <joint name="lift" type="prismatic"><parent link="palm"/><child link="f3"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="0" upper="0.01" effort="1" velocity="1"/></joint>
</robot>
)";
constexpr char kSliderDescription[] = R"({
  "name": "slider", "urdf": "slider.urdf",
  "fingers": [
    {"name": "F1", "links": ["f1"], "tip_pad": {"link": "f1", "direction": [1, 0, 0]},
     "inner_pad": {"link": "f1", "direction": [0, -1, 0]}},
    {"name": "F2", "links": ["f2"], "tip_pad": {"link": "f2", "direction": [1, 0, 0]},
     "inner_pad": {"link": "f2", "direction": [0, 1, 0]}},
    {"name": "F3", "links": ["f3"], "tip_pad": {"link": "f3", "direction": [0, 0, 1]},
     "inner_pad": {"link": "f3", "direction": [0, 0, -1]}}
  ],
  "palm": {"link": "palm", "direction": [0, 0, 1]}
})";

TEST(HandCollision, SelfDistanceOfSlidingBoxesIsExact) {
  const std::string dir = std::string(TRIGRASP_BINARY_DIR) + "/kinematics_test_tmp";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/slider.urdf") << kSliderUrdf;
  std::ofstream(dir + "/slider.json") << kSliderDescription;
  const HandModel m = LoadHand(dir + "/slider.json");
  const SelfCollisionChecker checker(m, /*include_palm=*/false, /*cutoff_m=*/1.0);
  HandData d(m);
  std::vector<LinkDistance> out;
  for (double s : {0.0, 0.01, 0.025, 0.033}) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
    const int slide = m.JointIndex("slide");  // every joint is a dof here: same index
    ASSERT_EQ(m.dof_names()[slide], "slide");
    q[slide] = s;
    ForwardKinematics(m, q, &d);
    checker.Distances(d, &out);
    const LinkDistance* f1f2 = nullptr;
    for (const LinkDistance& x : out) {
      if (x.link == m.LinkIndex("f1") && x.other_link == m.LinkIndex("f2")) f1f2 = &x;
    }
    ASSERT_NE(f1f2, nullptr);
    // FCL's GJK/EPA converge to 1e-6 (its default distance_tolerance).
    EXPECT_NEAR(f1f2->distance, 0.03 - s, 2e-6) << "s = " << s;
    // Moving F1 along +y (away from F2) increases the distance.
    EXPECT_GT(f1f2->direction.y(), 0.999) << "s = " << s;
    DofGradient g;
    SelfDistanceGradient(m, d, *f1f2, &g);
    EXPECT_NEAR(g[slide], -1.0, 1e-6) << "s = " << s;  // d(0.03 - s)/ds
    if (s < 0.03) {
      EXPECT_NEAR((f1f2->p_link - f1f2->p_other).norm(), f1f2->distance, 2e-6);
    }
  }
}

// Bundled hand: witness points lie on their hulls, and at q = 0 no kept pair touches.
TEST(HandCollision, Barrett8SelfDistanceWitnessesLieOnTheHulls) {
  const HandModel m = LoadHand("barrett8");
  const SelfCollisionChecker checker(m, false, 1.0);
  EXPECT_GT(checker.pairs().size(), 10u);
  HandData d(m);
  std::mt19937_64 rng(5);
  std::vector<LinkDistance> out;
  for (int t = 0; t < 20; ++t) {
    Eigen::VectorXd q(8);
    for (int i = 0; i < 8; ++i) {
      q[i] = std::uniform_real_distribution<double>(m.q_lower()[i], m.q_upper()[i])(rng);
    }
    ForwardKinematics(m, q, &d);
    checker.Distances(d, &out);
    for (const LinkDistance& x : out) {
      EXPECT_NE(m.link(x.link).finger, m.link(x.other_link).finger);
      for (const auto& [link, p_L] :
           {std::pair{x.link, x.p_L}, std::pair{x.other_link, x.p_other_L}}) {
        const LinkHull& hull = m.link(link).hull;
        const double outside =
            (hull.planes.topRows<3>().transpose() * p_L + hull.planes.row(3).transpose())
                .maxCoeff();
        EXPECT_LT(outside, 1e-6);  // on or inside the hull, to FCL's 1e-6 tolerance
      }
      if (x.distance > 0) {
        EXPECT_NEAR((x.p_link - x.p_other).norm(), x.distance, 1e-6);
      }
    }
  }
}

// GroupBounds carried along a motion: each barrett8 finger's proximal joint sweeps from open to
// closed in 0.02 rad steps past the tomato soup can, the cache told after each step how far the
// link can have moved (0.02 rad x a bound on its farthest hull point's distance from the joint
// axis: the hull centre's distance from the joint origin plus the hull radius). Below the cutoff
// the cached query gives exactly the plain query's distance; above it a lower bound of it.
TEST(HandCollision, CachedGroupBoundsGiveTheSameDistanceBelowTheCutoff) {
  const HandModel m = LoadHand("barrett8");
  const meshes::ObjectModel can = meshes::LoadObject(std::string(TRIGRASP_SOURCE_DIR) +
                                                     "/meshes/data/ycb/005_tomato_soup_can.obj");
  HandData d(m);
  HandObjectOptions options;
  options.cutoff_m = 0.002;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).matrix();  // fingers point down
  X.translation() = can.center() + Eigen::Vector3d(0.0, 0.0, 0.12);
  int exact = 0, bounded = 0;
  for (const Finger& f : m.fingers()) {
    const int j = f.flex_joints[0];
    const int dof = m.joint_dof()[j];
    int link = -1;
    for (int l = 0; l < m.num_links(); ++l) {
      if (m.link(l).joint == j) link = l;
    }
    ASSERT_GE(link, 0);
    GroupBounds cache;
    Eigen::VectorXd q = m.q_reference();
    for (double a = m.q_lower()[dof]; a <= m.q_upper()[dof]; a += 0.02) {
      q[dof] = a;
      ForwardKinematics(m, q, &d, FkLevel::kPoses);
      const LinkHull& hull = m.link(link).hull;
      const double reach = (d.X_HL[link] * hull.center - d.origin_H[j]).norm() + hull.radius;
      if (a > m.q_lower()[dof]) cache.Moved(0.02 * reach);
      const double plain = LinkObjectDistance(m, d, X, can, link, options).distance;
      const double cached = LinkObjectDistance(m, d, X, can, link, options, &cache).distance;
      if (plain <= options.cutoff_m) {
        ++exact;
        EXPECT_EQ(cached, plain) << "angle " << a;
      } else {
        ++bounded;
        EXPECT_LE(cached, plain + 1e-12) << "angle " << a;
      }
    }
  }
  EXPECT_GT(exact, 0);
  EXPECT_GT(bounded, 0);
}

// BoundedDistances, against a checker without cutoff (every pair by FCL): a pair with a link in
// the mask and within the cutoff reports the same FCL distance as Distances; one beyond it reports
// its bounding-sphere gap, which exceeds the cutoff and does not exceed the exact distance (the
// hulls lie inside their spheres); pairs without a masked link are absent.
TEST(HandCollision, BoundedSelfDistancesAreExactNearAndLowerBoundsFar) {
  const HandModel m = LoadHand("barrett8");
  const double cutoff = 0.01;
  const SelfCollisionChecker checker(m, true, cutoff);
  const SelfCollisionChecker exact(m, true, std::numeric_limits<double>::infinity());
  ASSERT_EQ(checker.pairs(), exact.pairs());
  HandData d(m);
  std::mt19937_64 rng(7);
  std::vector<LinkDistance> bounded, all;
  int near = 0, far = 0;
  for (int t = 0; t < 20; ++t) {
    Eigen::VectorXd q(m.num_dofs());
    for (int i = 0; i < m.num_dofs(); ++i) {
      q[i] = std::uniform_real_distribution<double>(m.q_lower()[i], m.q_upper()[i])(rng);
    }
    ForwardKinematics(m, q, &d);
    std::vector<char> mask(m.num_links(), 0);
    for (int l = 0; l < m.num_links(); ++l) mask[l] = (l + t) % 3 == 0;
    checker.BoundedDistances(d, mask, &bounded);
    exact.Distances(d, &all);
    std::size_t expected = 0;
    for (const LinkDistance& x : all) expected += mask[x.link] || mask[x.other_link];
    ASSERT_EQ(bounded.size(), expected);
    std::size_t k = 0;
    for (const LinkDistance& x : all) {
      if (!mask[x.link] && !mask[x.other_link]) continue;
      const LinkDistance& b = bounded[k++];
      ASSERT_EQ(b.link, x.link);
      ASSERT_EQ(b.other_link, x.other_link);
      const LinkHull& ha = m.link(x.link).hull;
      const LinkHull& hb = m.link(x.other_link).hull;
      const double gap = (d.X_HL[x.link] * ha.center - d.X_HL[x.other_link] * hb.center).norm() -
                         ha.radius - hb.radius;
      if (gap > cutoff) {
        ++far;
        EXPECT_DOUBLE_EQ(b.distance, gap);
        EXPECT_LE(b.distance, x.distance + 1e-9);
      } else {
        ++near;
        EXPECT_DOUBLE_EQ(b.distance, x.distance);
      }
    }
  }
  EXPECT_GT(near, 0);
  EXPECT_GT(far, 0);
  EXPECT_THROW(checker.BoundedDistances(d, std::vector<char>(2, 1), &bounded),
               std::invalid_argument);
}

// The KG-3's proximal travel is limited by the fingers meeting (kg3.json: the meshes first
// touch at 1.35 rad with straight tips): open (q = 0) and at 1.30 rad every finger pair is
// apart; at 1.40 rad and fully closed (the URDF limit 1.51) two fingertips interpenetrate by
// several millimetres, which the hull-hull check reports as a negative distance.
TEST(HandCollision, ClosedKg3FingersPenetrateEachOther) {
  const HandModel m = LoadHand("kg3");
  const SelfCollisionChecker checker(m, false, 1.0);
  EXPECT_EQ(checker.pairs().size(), 12u);  // 3 finger pairs x 2 x 2 links, none touching open
  HandData d(m);
  std::vector<LinkDistance> out;
  auto closest = [&](double proximal) {
    Eigen::VectorXd q = Eigen::VectorXd::Constant(m.num_dofs(), proximal);
    ForwardKinematics(m, q, &d);
    checker.Distances(d, &out);
    double worst = std::numeric_limits<double>::infinity();
    for (const LinkDistance& x : out) {
      EXPECT_NE(m.link(x.link).finger, m.link(x.other_link).finger);
      worst = std::min(worst, x.distance);
    }
    return worst;
  };
  EXPECT_GT(closest(0.0), 0.01);  // F2 and F3 side by side: 2 cm apart
  EXPECT_GT(closest(1.30), 0.0);
  EXPECT_LT(closest(1.40), -0.003);
  EXPECT_LT(closest(m.q_upper()[0]), -0.01);
}

}  // namespace
}  // namespace trigrasp::kinematics

// EvaluateGraspQuality: validation of bad input, and epsilon / volume from the Qhull hull.
#include "quality/grasp_quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "quality/qhull_reference.h"
#include "quality/ray_shooting.h"
#include "tests/quality/test_grasps.h"

namespace trigrasp::quality {
namespace {

using testing::SphereEquator;

WrenchFrame Frame(double rho) {
  WrenchFrame f;
  f.torque_scale = rho;
  return f;
}

// Expects std::invalid_argument whose message starts with `prefix`.
void ExpectInvalid(const std::vector<Contact>& contacts, const QualityOptions& o,
                   const WrenchFrame& f, const std::string& prefix) {
  try {
    EvaluateGraspQuality(contacts, o, f);
    ADD_FAILURE() << "no exception, expected " << prefix;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
  }
}

TEST(GraspQualityValidation, RejectsBadInputNamingTheField) {
  const auto good = SphereEquator({0, 100, 240});
  const QualityOptions o;
  const WrenchFrame f = Frame(0.035);
  ExpectInvalid({good[0]}, o, f, "contacts: 1 given");
  ExpectInvalid({}, o, f, "contacts: 0 given");
  auto bad = good;
  bad[2].nhat_OC *= 0.5;
  ExpectInvalid(bad, o, f, "contacts[2].normal: length 0.5 is not 1");
  bad = good;
  bad[1].nhat_OC.setZero();
  ExpectInvalid(bad, o, f, "contacts[1].normal: length 0 is not 1");
  bad = good;
  bad[1].nhat_OC[2] = std::nan("");
  ExpectInvalid(bad, o, f, "contacts[1].normal: not finite");
  bad = good;
  bad[0].p_OC[0] = std::numeric_limits<double>::infinity();
  ExpectInvalid(bad, o, f, "contacts[0].point: not finite");
  bad = good;
  bad[2].p_OC = bad[0].p_OC + Eigen::Vector3d(1e-12, 0, 0);
  ExpectInvalid(bad, o, f, "contacts[2].point: coincides with contacts[0].point");
  QualityOptions bad_o;
  bad_o.friction = -0.2;
  ExpectInvalid(good, bad_o, f, "friction:");
  bad_o = QualityOptions{};
  bad_o.cone_edges = 2;
  ExpectInvalid(good, bad_o, f, "cone_edges:");
  bad_o = QualityOptions{};
  bad_o.torsional_friction = -0.01;
  ExpectInvalid(good, bad_o, f, "torsional_friction:");
  // Too many wrench points for the hull: refused at once (a 6-D hull of 1230 points would take
  // minutes; fuzz finding cone_edges_410_three_contacts).
  bad_o = QualityOptions{};
  bad_o.cone_edges = 410;
  ExpectInvalid(good, bad_o, f, "cone_edges: 410 with 3 contacts gives 1230 wrenches");
  bad_o.model = ContactModel::kFrictionless;  // 3 wrenches: the edge count is irrelevant
  EXPECT_NO_THROW(EvaluateGraspQuality(good, bad_o, f));
  ExpectInvalid(good, o, Frame(0.0), "torque_scale:");
  ExpectInvalid(good, o, Frame(-1.0), "torque_scale:");
  ExpectInvalid(good, o, Frame(std::nan("")), "torque_scale:");
}

// A contact 4,444 km from two others 5 cm apart (fuzz finding qhull_degenerate_contact_4000km):
// the fast path still answers, but the 6-D wrench set is numerically degenerate for Qhull, which
// is reported as bad input naming the contacts and carrying Qhull's code, not as a crash.
TEST(GraspQualityValidation, DegenerateWrenchSetForQhullIsBadInput) {
  const std::vector<Contact> contacts = {
      {Eigen::Vector3d(0.09, 4444440.0, 0.0), Eigen::Vector3d(-1.0, 0.0, 0.0)},
      {Eigen::Vector3d(-0.02, -0.04330127018922192, 0.02),
       Eigen::Vector3d(0.5, -0.8660254037844386, 0.0)},
      {Eigen::Vector3d(-0.05, -0.04330127018922192, 0.02),
       Eigen::Vector3d(0.5, 0.8660254037844386, 0.0)}};
  WrenchFrame f;  // as `trigrasp quality` defaults it: the origin and DefaultTorqueScale
  f.torque_scale = DefaultTorqueScale(contacts, f.center);
  try {
    EvaluateGraspQuality(contacts, QualityOptions{}, f);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contacts: the grasp wrench space is numerically "
                                         "degenerate (Qhull: QH"),
              std::string::npos)
        << e.what();
  }
}

// Friction 3.3e56 (fuzz finding friction_3e56_volume_overflow): the hull volume, a product of six
// coordinates of size ~1e56, overflows to inf; that is reported as bad input, never returned.
TEST(GraspQualityValidation, OverflowingWrenchSpaceIsBadInput) {
  const std::vector<Contact> contacts = {
      {Eigen::Vector3d(0.05, 0.0, 0.0), Eigen::Vector3d(-1.0, 0.0, 0.0)},
      {Eigen::Vector3d(-5.02499999999999999, 0.04330127018588801, 0.01),
       Eigen::Vector3d(0.4999999999999998, -0.8660254037044387, 0.0)},
      {Eigen::Vector3d(-0.025000000000000022, -0.04330127018922192, 0.02),
       Eigen::Vector3d(0.5000000000000004, 0.8660254037844384, 0.0)}};
  WrenchFrame f;  // as `trigrasp quality` defaults it (the reproducer's exact numbers)
  f.torque_scale = DefaultTorqueScale(contacts, f.center);
  QualityOptions o;
  o.friction = 333333333333333333333333333333333333333333333333333333330.5;
  try {
    EvaluateGraspQuality(contacts, o, f);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("overflows double precision"), std::string::npos)
        << e.what();
  }
  o.friction = 1e3;  // large but representable: every measure finite
  const GraspQuality q = EvaluateGraspQuality(contacts, o, f);
  EXPECT_TRUE(std::isfinite(q.volume) && std::isfinite(q.epsilon) && std::isfinite(q.s));
}

// Normals within 1e-6 of unit length are accepted and normalised: the result equals that of the
// exactly unit normals up to the effect of the normalisation round-off (~1e-16).
TEST(GraspQualityValidation, AcceptsNearlyUnitNormals) {
  const auto exact = SphereEquator({0, 100, 240});
  auto nearly = exact;
  nearly[0].nhat_OC *= 1.0 + 9e-7;
  nearly[1].nhat_OC *= 1.0 - 9e-7;
  const QualityOptions o;
  const GraspQuality a = EvaluateGraspQuality(exact, o, Frame(0.035));
  const GraspQuality b = EvaluateGraspQuality(nearly, o, Frame(0.035));
  EXPECT_NEAR(a.J, b.J, 1e-12);
  EXPECT_NEAR(a.epsilon, b.epsilon, 1e-12);
}

// The full evaluation reports the fast path's s, d, J and the hull's epsilon and volume.
TEST(GraspQuality, CombinesFastPathAndHull) {
  const auto contacts = SphereEquator({0, 100, 240});
  const QualityOptions o;
  const WrenchFrame f = Frame(0.035);
  const GraspQuality q = EvaluateGraspQuality(contacts, o, f);
  RayShootingWorkspace ws(3, 8);
  const RayShootingResult r = RayShoot(contacts.data(), 3, o, f, &ws);
  const HullQuality h = QhullRayShoot(contacts, o, f);
  EXPECT_EQ(q.force_closure, r.force_closure);
  EXPECT_EQ(q.J, r.J);
  EXPECT_EQ(q.s, r.s);
  EXPECT_EQ(q.d, r.d);
  EXPECT_EQ(q.epsilon, h.epsilon);
  EXPECT_EQ(q.volume, h.volume);
  EXPECT_GT(q.epsilon, 0.0);
  EXPECT_GT(q.volume, 0.0);
  // epsilon <= s: the nearest facet is no farther from O than where the ray through O leaves W
  // measured from P, minus d... precisely: the ball of radius epsilon about O lies in W, so the
  // exit point Q is at least epsilon beyond O: s >= d + epsilon.
  EXPECT_GE(q.s, q.d + q.epsilon - 1e-12);
  // Not force closure: epsilon = 0 but the volume is still reported.
  const GraspQuality crossed =
      EvaluateGraspQuality(testing::BoxPinch(0.03, 0.05, -0.04, 0.02), o, Frame(0.0735));
  EXPECT_FALSE(crossed.force_closure);
  EXPECT_EQ(crossed.epsilon, 0.0);
  EXPECT_GT(crossed.volume, 0.0);
  // Rank deficient: everything zero, J = -1.
  const GraspQuality two = EvaluateGraspQuality(SphereEquator({0, 180}), o, f);
  EXPECT_FALSE(two.force_closure);
  EXPECT_EQ(two.J, -1.0);
  EXPECT_EQ(two.volume, 0.0);
  EXPECT_EQ(two.epsilon, 0.0);
}

// Hand-derived epsilon and volume for the cube grasp of ray_shooting_test (HandDerivedCubeGrasp):
// W is the free sum R1 + R2 + R3 of rectangles in complementary 2-planes, R1 = [-1,1]x[-0.4,0.2],
// R2 = R3 = [-1,1]x[-0.3,0.3]. Its facets are {x : y1.x1 + y2.x2 + y3.x3 = 1} with y_i a vertex
// of the polar of R_i (polar vertices: (+-1, 0) for the edges f = +-1 and (0, 1/b) for the edge
// tau = b), at distance 1/|y| from O. The nearest facet takes the longest y_i in each plane:
// (0, 1/0.2) in R1 and (0, +-1/0.3) in R2, R3, so epsilon = 1 / sqrt(25 + 2 / 0.09). Volume of a
// free sum of 2-D bodies containing O: (2! 2! 2! / 6!) area1 area2 area3 = (8/720) 1.2^3 = 0.0192.
TEST(GraspQuality, HandDerivedEpsilonAndVolume) {
  const double h = 0.3, c = 0.1;
  std::vector<Contact> contacts;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                        ez = Eigen::Vector3d::UnitZ();
  contacts.push_back({Eigen::Vector3d(0.5, 0, c + h), -ex});
  contacts.push_back({Eigen::Vector3d(0.5, 0, c - h), -ex});
  contacts.push_back({Eigen::Vector3d(-0.5, 0, -c + h), ex});
  contacts.push_back({Eigen::Vector3d(-0.5, 0, -c - h), ex});
  for (double b : {h, -h}) {
    contacts.push_back({Eigen::Vector3d(b, 0.5, 0), -ey});
    contacts.push_back({Eigen::Vector3d(b, -0.5, 0), ey});
    contacts.push_back({Eigen::Vector3d(0, b, 0.5), -ez});
    contacts.push_back({Eigen::Vector3d(0, b, -0.5), ez});
  }
  QualityOptions o;
  o.model = ContactModel::kFrictionless;
  const GraspQuality q = EvaluateGraspQuality(contacts, o, Frame(1.0));
  // Qhull's facet normals and volume are exact to ~1e-14 for O(1) data.
  EXPECT_NEAR(q.epsilon, 1.0 / std::sqrt(25.0 + 2.0 / 0.09), 1e-12);
  EXPECT_NEAR(q.volume, 0.0192, 1e-12);
  EXPECT_NEAR(q.J, 6.0, 1e-12);
}

// The 6-cube [-1,1]^6 shifted by c: epsilon = min_i (1 - |c_i|), volume 2^6 = 64.
TEST(QhullReference, ShiftedHypercube) {
  Eigen::Matrix<double, 6, 64> w;
  const Eigen::Matrix<double, 6, 1> c =
      (Eigen::Matrix<double, 6, 1>() << 0.2, -0.5, 0.1, 0.3, -0.05, 0.25).finished();
  for (int k = 0; k < 64; ++k) {
    for (int i = 0; i < 6; ++i) w(i, k) = c[i] + (((k >> i) & 1) ? 1.0 : -1.0);
  }
  const HullQuality h = QhullRayShoot(w);
  ASSERT_EQ(h.status, HullStatus::kOk) << h.message;
  EXPECT_NEAR(h.volume, 64.0, 1e-10);
  EXPECT_NEAR(h.epsilon, 0.5, 1e-12);
  EXPECT_NEAR(h.s, c.norm() / 0.5, 1e-12);
  EXPECT_TRUE(h.force_closure);
}

// Nearly flat wrench sets: the rank rule or Qhull decides, and Qhull errors come back as a
// status with Qhull's message, never as a crash or a print.
TEST(QhullReference, DegenerateInputNeverCrashes) {
  for (double thickness : {1e-3, 1e-6, 1e-8, 1e-9, 1e-10, 1e-13, 0.0}) {
    Eigen::Matrix<double, 6, 64> w;
    for (int k = 0; k < 64; ++k) {
      for (int i = 0; i < 6; ++i) w(i, k) = 0.1 + (((k >> i) & 1) ? 1.0 : -1.0);
      w(5, k) *= thickness;
    }
    const HullQuality h = QhullRayShoot(w);
    if (h.status == HullStatus::kQhullError) {
      EXPECT_FALSE(h.message.empty());
    } else if (h.status == HullStatus::kOk) {
      EXPECT_NEAR(h.volume, 64.0 * thickness, 1e-9 * 64.0 * thickness + 1e-12);
    } else {
      EXPECT_LT(thickness, 1e-9 * 1.01);  // rank rule: singular value ratio ~ thickness
    }
  }
}

}  // namespace
}  // namespace trigrasp::quality

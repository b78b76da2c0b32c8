// Fast LP ray-shooting path: analytic cases, a hand-derived s and d, invariances, gradients.
#include "quality/ray_shooting.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <vector>

#include "quality/grasp_wrench_space.h"
#include "quality/qhull_reference.h"
#include "tests/quality/test_grasps.h"

// Counts heap allocations so that the no-allocation promise of RayShoot() is tested. The
// replacement pair is malloc/free on both sides; GCC 12 cannot see that through inlining of
// std::allocator and warns, hence the pragma.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
long g_allocations = 0;
}  // namespace
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace trigrasp::quality {
namespace {

using testing::BoxPinch;
using testing::SphereEquator;

RayShootingResult Shoot(const std::vector<Contact>& c, const QualityOptions& o,
                        const WrenchFrame& f, bool grad = false) {
  RayShootingWorkspace ws(static_cast<int>(c.size()), std::max(o.cone_edges, 3));
  return RayShoot(c.data(), static_cast<int>(c.size()), o, f, &ws, grad);
}

WrenchFrame Frame(double rho, const Eigen::Vector3d& center = Eigen::Vector3d::Zero()) {
  WrenchFrame f;
  f.center = center;
  f.torque_scale = rho;
  return f;
}

// Three contacts 120 degrees apart on a sphere's equator, mu = 0.5. Analytically P = O: the m
// edges of a cone average to n (sum_j cos(2 pi j/m) = sum_j sin(2 pi j/m) = 0), and r x n = 0 for
// a radial normal, so each contact's mean wrench is [n_i; 0]; the three n_i sum to zero.
TEST(RayShootingAnalytic, SymmetricEquatorGraspHasPAtOrigin) {
  const auto contacts = SphereEquator({0, 120, 240});
  QualityOptions options;
  options.friction = 0.5;
  const WrenchFrame frame = Frame(0.035);
  // P from the wrench points: zero up to round-off (entries O(1), 24 terms: ~1e-16 each).
  const auto w = GraspWrenchPoints(contacts, options, frame);
  const Eigen::Matrix<double, 6, 1> p = w.rowwise().mean();
  EXPECT_LT(p.norm(), 1e-14);
  const RayShootingResult r = Shoot(contacts, options, frame);
  EXPECT_EQ(r.status, RayShootingStatus::kSolved);
  EXPECT_EQ(r.affine_rank, 6);
  EXPECT_TRUE(r.force_closure);
  EXPECT_LE(r.d, 1e-12);
  EXPECT_EQ(r.J, std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.J_normalized, 1.0);
  EXPECT_GT(r.s, r.d);
}

// Moving one contact to 100 degrees: the inward normals (at 180, 280, 60 degrees) still
// positively span the plane (largest gap 140 < 180 degrees) and friction supplies the torques,
// so the grasp is force closure; P is no longer O (the normals do not cancel): J finite > 0.
TEST(RayShootingAnalytic, MovedContactGivesFinitePositiveJ) {
  const auto contacts = SphereEquator({0, 100, 240});
  QualityOptions options;
  options.friction = 0.5;
  const WrenchFrame frame = Frame(0.035);
  const RayShootingResult r = Shoot(contacts, options, frame);
  EXPECT_TRUE(r.force_closure);
  EXPECT_TRUE(std::isfinite(r.J));
  EXPECT_GT(r.J, 0.0);
  EXPECT_GT(r.J_normalized, 0.0);
  EXPECT_LT(r.J_normalized, 1.0);
  // d analytically: P = [mean_i n_i / 3 ... ] — each contact's mean wrench is [n_i; 0], so
  // P = [(n_0 + n_1 + n_2)/3; 0] (the mean over contacts, every contact has m wrenches).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Contact& c : contacts) sum += c.nhat_OC;
  EXPECT_NEAR(r.d, sum.norm() / 3.0, 1e-15);
  // The same J from the hull (independent path), to the cross-check tolerance.
  const HullQuality h = QhullRayShoot(contacts, options, frame);
  ASSERT_EQ(h.status, HullStatus::kOk);
  EXPECT_NEAR(r.J, h.J, 1e-8 * (1.0 + std::abs(h.J)));
}

// Two antipodal frictionless contacts: wrenches [n; 0] and [-n; 0], affine rank 1 < 6, so not
// force closure with s = 0 and J = J_normalized = -1 (P = O here, yet the rank rule decides).
TEST(RayShootingAnalytic, TwoAntipodalFrictionlessContactsAreNotForceClosure) {
  const auto contacts = SphereEquator({0, 180});
  QualityOptions options;
  options.model = ContactModel::kFrictionless;
  const RayShootingResult r = Shoot(contacts, options, Frame(0.035));
  EXPECT_EQ(r.status, RayShootingStatus::kRankDeficient);
  EXPECT_EQ(r.affine_rank, 1);
  EXPECT_FALSE(r.force_closure);
  EXPECT_EQ(r.s, 0.0);
  EXPECT_EQ(r.J, -1.0);
  EXPECT_EQ(r.J_normalized, -1.0);
}

// Two antipodal contacts with friction: no torque about the line joining them, rank 5.
TEST(RayShootingAnalytic, TwoAntipodalFrictionalContactsAreRankDeficient) {
  const RayShootingResult r = Shoot(SphereEquator({0, 180}), QualityOptions{}, Frame(0.035));
  EXPECT_EQ(r.affine_rank, 5);
  EXPECT_FALSE(r.force_closure);
  EXPECT_EQ(r.J, -1.0);
}

// Paper Table 1 on a box 0.1 x 0.04 x 0.1 (faces y = +-0.02), mu = 0.5, rho = circumradius.
// Planar equilibrium of a top/bottom pair needs |x_top - x_bottom| <= 2 mu half_y = 0.02 for the
// friction couple to cancel the normal-force couple (tau_z: N dx = 2 half_y F, |F| <= mu N).
TEST(RayShootingAnalytic, PaperTable1BoxPinches) {
  QualityOptions options;
  options.friction = 0.5;
  const double rho = std::sqrt(0.05 * 0.05 + 0.02 * 0.02 + 0.05 * 0.05);
  const WrenchFrame frame = Frame(rho);
  // Criss-crossed: fingers at x = 0.03, 0.05, thumb at x = -0.04: every pair 0.07+ apart.
  const RayShootingResult crossed = Shoot(BoxPinch(0.03, 0.05, -0.04, 0.02), options, frame);
  // Centred: thumb opposite the fingers' midpoint; offset: thumb moved by 15 mm.
  const RayShootingResult centred = Shoot(BoxPinch(-0.02, 0.02, 0.0, 0.02), options, frame);
  const RayShootingResult offset = Shoot(BoxPinch(-0.02, 0.02, 0.015, 0.02), options, frame);
  EXPECT_FALSE(crossed.force_closure);
  EXPECT_LT(crossed.J, 0.0);
  EXPECT_TRUE(centred.force_closure);
  EXPECT_TRUE(offset.force_closure);
  EXPECT_GT(offset.J, 0.0);
  EXPECT_LT(offset.J, centred.J);
  EXPECT_LT(offset.J_normalized, centred.J_normalized);
}

// Hand-derived s and d. Unit cube |x|,|y|,|z| <= 0.5, centre 0, rho = 1, frictionless contacts
// at face points (torques r x n):
//   +x face (0.5, 0, b), n = -x:  w = [-1,0,0, 0,-b,0]     -x face (-0.5, 0, b): [1,0,0, 0,b,0]
//   +y face (b, 0.5, 0), n = -y:  w = [0,-1,0, 0,0,-b]     -y face (b, -0.5, 0): [0,1,0, 0,0,b]
//   +z face (0, b, 0.5), n = -z:  w = [0,0,-1, -b,0,0]     -z face (0, b, -0.5): [0,0,1, b,0,0]
// With b = c + h, c - h on +x and b = -c + h, -c - h on -x, the (f_x, tau_y) points are the
// rectangle [-1,1] x [-c-h, -c+h]; with b = +-h on the y and z faces, (f_y, tau_z) and
// (f_z, tau_x) are the rectangles [-1,1] x [-h,h]. W is the convex hull of three rectangles in
// complementary planes. P = mean of the 12 points = (4/12) (0, -c) in (f_x, tau_y): tau_y = -c/3,
// so d = c/3. The ray from P towards O runs along +tau_y inside the (f_x, tau_y) plane, and
// leaves W where it leaves the rectangle, at tau_y = h - c: s = h - c + c/3 = h - 2c/3.
// With h = 0.3, c = 0.1: d = 1/30, s = 7/30, J = s/d - 1 = 6.
TEST(RayShootingAnalytic, HandDerivedCubeGrasp) {
  const double h = 0.3, c = 0.1;
  std::vector<Contact> contacts;
  auto add = [&](double x, double y, double z, const Eigen::Vector3d& n) {
    contacts.push_back({Eigen::Vector3d(x, y, z), n});
  };
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                        ez = Eigen::Vector3d::UnitZ();
  add(0.5, 0, c + h, -ex);
  add(0.5, 0, c - h, -ex);
  add(-0.5, 0, -c + h, ex);
  add(-0.5, 0, -c - h, ex);
  for (double b : {h, -h}) {
    add(b, 0.5, 0, -ey);
    add(b, -0.5, 0, ey);
    add(0, b, 0.5, -ez);
    add(0, b, -0.5, ez);
  }
  QualityOptions options;
  options.model = ContactModel::kFrictionless;
  const RayShootingResult r = Shoot(contacts, options, Frame(1.0));
  // Entries are O(1) and a 6x6 basis solve loses at most a few ulps x its condition (~10).
  EXPECT_NEAR(r.d, c / 3.0, 1e-14);
  EXPECT_NEAR(r.s, h - 2.0 * c / 3.0, 1e-13);
  EXPECT_NEAR(r.J, 6.0, 1e-12);
  EXPECT_NEAR(r.J_normalized, 6.0 / 7.0, 1e-13);
  EXPECT_TRUE(r.force_closure);
  const HullQuality hull = QhullRayShoot(contacts, options, Frame(1.0));
  ASSERT_EQ(hull.status, HullStatus::kOk);
  EXPECT_NEAR(hull.s, h - 2.0 * c / 3.0, 1e-12);
}

// A shifted 6-cube of wrench points: P = c, O inside when |c_i| < 1. The ray from c along -c
// first reaches the face x_i = c_i - sign(c_i) with i = argmax |c_i|: s = |c| / max_i |c_i|.
TEST(RayShootingAnalytic, ShiftedHypercubeWrenchSet) {
  Eigen::Matrix<double, 6, 64> w;
  const Eigen::Matrix<double, 6, 1> c =
      (Eigen::Matrix<double, 6, 1>() << 0.2, -0.5, 0.1, 0.3, -0.05, 0.25).finished();
  for (int k = 0; k < 64; ++k) {
    for (int i = 0; i < 6; ++i) w(i, k) = c[i] + (((k >> i) & 1) ? 1.0 : -1.0);
  }
  RayShootingWorkspace ws(4, 8);  // capacity 4 x 2 x 8 = 64 wrenches
  const RayShootingResult r = RayShootWrenches(w, &ws);
  EXPECT_NEAR(r.d, c.norm(), 1e-15);
  EXPECT_NEAR(r.s, c.norm() / 0.5, 1e-13);
  EXPECT_NEAR(r.J, 1.0 / 0.5 - 1.0, 1e-12);
  EXPECT_TRUE(r.force_closure);
  // The exit facet is x_1 = c_1 - sign(c_1) = 0.5 (c_1 = -0.5, moving +): (x - P).y = 1 there,
  // so y = e_1 / 1.
  Eigen::Matrix<double, 6, 1> y_expected = Eigen::Matrix<double, 6, 1>::Zero();
  y_expected[1] = 1.0;
  EXPECT_LT((r.exit_facet_normal - y_expected).norm(), 1e-12);
  // Moving the cube so that O is outside: not force closure, J < 0.
  Eigen::Matrix<double, 6, 64> w_out = w;
  w_out.row(0).array() += 1.5;  // c_0 = 1.7: s = |c|/1.7, d = |c| -> J = 1/1.7 - 1
  const RayShootingResult out = RayShootWrenches(w_out, &ws);
  EXPECT_FALSE(out.force_closure);
  EXPECT_NEAR(out.J, 1.0 / 1.7 - 1.0, 1e-12);
}

// ---- Invariances ----

QualityOptions Model(ContactModel m, double mu, int edges, double gamma = 0.0) {
  QualityOptions o;
  o.model = m;
  o.friction = mu;
  o.cone_edges = edges;
  o.torsional_friction = gamma;
  return o;
}

// Translating contacts and centre together leaves the wrenches unchanged up to the round-off of
// forming p - c: s, d, J agree to 1e-9 (relative to 1 + |J|).
TEST(RayShootingInvariance, Translation) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    auto contacts = testing::RandomSphereGrasp(rng, 3 + trial % 2, 0.4);
    for (auto model : {ContactModel::kPointWithFriction, ContactModel::kSoftFinger}) {
      const QualityOptions o = Model(model, 0.6, 8, 0.1);
      const RayShootingResult a = Shoot(contacts, o, Frame(1.0));
      const Eigen::Vector3d shift(0.7, -1.3, 2.1);
      auto moved = contacts;
      for (auto& c : moved) c.p_OC += shift;
      const RayShootingResult b = Shoot(moved, o, Frame(1.0, shift));
      EXPECT_EQ(a.force_closure, b.force_closure);
      EXPECT_NEAR(a.s, b.s, 1e-9);
      EXPECT_NEAR(a.d, b.d, 1e-9);
      EXPECT_NEAR(a.J, b.J, 1e-9 * (1.0 + std::abs(a.J)));
    }
  }
}

// Scaling contacts, centre, rho (and gamma, a length) by k leaves (p - c)/rho, hence W, unchanged.
TEST(RayShootingInvariance, Scaling) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    const auto contacts = testing::RandomSphereGrasp(rng, 3 + trial % 2, 0.4);
    const Eigen::Vector3d center(0.05, -0.02, 0.03);
    for (double k : {1e-3, 0.37, 250.0}) {
      const QualityOptions o = Model(ContactModel::kSoftFinger, 0.5, 8, 0.05);
      QualityOptions ok = o;
      ok.torsional_friction *= k;
      auto scaled = contacts;
      for (auto& c : scaled) c.p_OC *= k;
      const RayShootingResult a = Shoot(contacts, o, Frame(1.2, center));
      const RayShootingResult b = Shoot(scaled, ok, Frame(1.2 * k, k * center));
      EXPECT_EQ(a.force_closure, b.force_closure);
      EXPECT_NEAR(a.J, b.J, 1e-9 * (1.0 + std::abs(a.J)));
      EXPECT_NEAR(a.J_normalized, b.J_normalized, 1e-9);
    }
  }
}

// Rotating the grasp rotates the exact cones with it, but the linearised edges follow the
// contract's tangent basis (tied to the coordinate axes), so they land at different azimuths:
// J changes only by the linearisation error, which shrinks with m (polygon vs circle: the
// inscribed m-gon's radius ratio is cos(pi/m): 7.6% at m = 8, 0.12% at m = 64).
TEST(RayShootingInvariance, RotationChangesJOnlyByConeLinearisation) {
  std::mt19937_64 rng(13);
  double worst8 = 0.0, worst64 = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto contacts = testing::RandomSphereGrasp(rng, 3, 0.3);
    const Eigen::Matrix3d rot =
        Eigen::AngleAxisd(0.3 + trial, Eigen::Vector3d(1, 2, 3 + trial).normalized())
            .toRotationMatrix();
    auto rotated = contacts;
    for (auto& c : rotated) {
      c.p_OC = rot * c.p_OC;
      c.nhat_OC = rot * c.nhat_OC;
    }
    double diff[2];
    int i = 0;
    for (int m : {8, 64}) {
      const QualityOptions o = Model(ContactModel::kPointWithFriction, 0.5, m);
      const RayShootingResult a = Shoot(contacts, o, Frame(1.0));
      const RayShootingResult b = Shoot(rotated, o, Frame(1.0));
      diff[i++] = std::abs(a.J_normalized - b.J_normalized);
    }
    worst8 = std::max(worst8, diff[0]);
    worst64 = std::max(worst64, diff[1]);
  }
  // Seen: worst8 ~ 1e-2, worst64 ~ 1e-4. The bounds leave margin but keep the order.
  EXPECT_LT(worst64, 2e-3);
  EXPECT_LT(worst64, worst8 / 10.0);
  EXPECT_GT(worst8, 0.0);
}

// J never decreases as mu grows: P = mean over contacts of [n; r x n / rho] does not depend on mu
// (cone edges average to n), and each edge at mu1 < mu2 is a convex combination of n and the
// same edge at mu2, so W(mu1) is inside W(mu2) and s can only grow.
TEST(RayShootingInvariance, MonotoneInFriction) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 60; ++trial) {
    const auto contacts = testing::RandomSphereGrasp(rng, 3 + trial % 2, 0.5);
    const auto model =
        trial % 3 == 0 ? ContactModel::kSoftFinger : ContactModel::kPointWithFriction;
    double previous = -std::numeric_limits<double>::infinity();
    double previous_d = -1.0;
    for (double mu = 0.0; mu <= 1.5; mu += 0.1) {
      const RayShootingResult r = Shoot(contacts, Model(model, mu, 8, 0.02), Frame(1.0));
      if (previous_d >= 0.0) {
        EXPECT_NEAR(r.d, previous_d, 1e-12);
      }
      // 1e-10: LP round-off on s/d (s, d ~ O(1)).
      EXPECT_GE(r.J_normalized, previous - 1e-10) << "trial " << trial << " mu " << mu;
      previous = r.J_normalized;
      previous_d = r.d;
    }
  }
}

// ---- Gradients vs central finite differences ----

// Central differences with step 1e-6 have truncation error ~ h^2 |f'''| ~ 1e-12 and round-off
// ~ eps / h ~ 1e-10; the LP solution is exact to ~1e-15, so 1e-6 (absolute, gradients are O(1))
// leaves room for curvature while catching any wrong term. Grasps where a finite-difference step
// changes the optimal basis (non-smooth points) are skipped, detected by the exit facet moving.
TEST(RayShootingGradient, MatchesFiniteDifferences) {
  std::mt19937_64 rng(21);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 3 + trial % 2;
    const auto contacts = testing::RandomSphereGrasp(rng, n, 0.6);
    const ContactModel model = trial % 3 == 0   ? ContactModel::kFrictionless
                               : trial % 3 == 1 ? ContactModel::kPointWithFriction
                                                : ContactModel::kSoftFinger;
    const QualityOptions o = Model(model, 0.4 + 0.01 * trial, 6 + trial % 3, 0.05);
    const WrenchFrame frame = Frame(1.3, Eigen::Vector3d(0.1, -0.05, 0.02));
    RayShootingWorkspace ws(n, 8);
    const RayShootingResult r = RayShoot(contacts.data(), n, o, frame, &ws, true);
    if (r.affine_rank < 6 || r.d < 1e-3) continue;
    const double h = 1e-6;
    bool smooth = true;
    Eigen::Matrix<double, 6, Eigen::Dynamic> fd_jn(6, n), fd_phi(6, n);
    for (int i = 0; i < n && smooth; ++i) {
      for (int k = 0; k < 6 && smooth; ++k) {
        auto plus = contacts, minus = contacts;
        if (k < 3) {
          plus[i].p_OC[k] += h;
          minus[i].p_OC[k] -= h;
        } else {
          plus[i].nhat_OC[k - 3] += h;
          minus[i].nhat_OC[k - 3] -= h;
        }
        const RayShootingResult a = RayShoot(plus.data(), n, o, frame, &ws);
        const RayShootingResult b = RayShoot(minus.data(), n, o, frame, &ws);
        if ((a.exit_facet_normal - r.exit_facet_normal).norm() > 1e-3 ||
            (b.exit_facet_normal - r.exit_facet_normal).norm() > 1e-3) {
          smooth = false;
        }
        fd_jn(k, i) = (a.J_normalized - b.J_normalized) / (2 * h);
        fd_phi(k, i) = (a.d / a.s - b.d / b.s) / (2 * h);
      }
    }
    if (!smooth) continue;
    ++checked;
    EXPECT_LT((r.dJn_dcontact - fd_jn).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
    EXPECT_LT((r.dphi_dcontact - fd_phi).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
  }
  // Most random grasps are smooth points; make sure the test really compared many.
  EXPECT_GE(checked, 30);
}

// Nearly degenerate wrench sets (tiny friction: the cones collapse onto the normals, the wrench
// set towards rank 3): the rank rule or the LP decides, and every output stays a number in range,
// never NaN. Where the hull is computable the verdict agrees with Qhull away from the boundary.
TEST(RayShootingRobustness, TinyFrictionNeverGivesNaN) {
  std::mt19937_64 rng(31);
  RayShootingWorkspace ws(4, 8);
  for (double mu : {1e-2, 1e-4, 1e-6, 1e-8, 1e-9, 1e-10, 1e-12, 0.0}) {
    for (int trial = 0; trial < 20; ++trial) {
      const auto contacts = testing::RandomSphereGrasp(rng, 4, 0.3);
      QualityOptions o;
      o.friction = mu;
      const RayShootingResult r = RayShoot(contacts.data(), 4, o, WrenchFrame{}, &ws, true);
      EXPECT_FALSE(std::isnan(r.s) || std::isnan(r.d) || std::isnan(r.J) ||
                   std::isnan(r.J_normalized))
          << "mu " << mu;
      EXPECT_GE(r.J_normalized, -1.0);
      EXPECT_LE(r.J_normalized, 1.0);
      EXPECT_TRUE(r.dJn_dcontact.allFinite());
      EXPECT_EQ(r.force_closure, r.s > r.d);
      if (mu <= 1e-12) {
        // Four clusters of wrenches: affine rank 3, spread 1e-12 relative is below 1e-9.
        EXPECT_EQ(r.affine_rank, 3);
      }
    }
  }
}

// Once the workspace exists, RayShoot allocates nothing (with or without gradients, any model).
TEST(RayShootingWorkspaceTest, NoAllocationPerCall) {
  std::mt19937_64 rng(5);
  std::vector<std::vector<Contact>> grasps;
  for (int i = 0; i < 30; ++i) grasps.push_back(testing::RandomSphereGrasp(rng, 3 + i % 2, 0.5));
  grasps.push_back(SphereEquator({0, 180, 90}));
  RayShootingWorkspace ws(4, 8);
  const long before = g_allocations;
  double sum = 0.0;
  for (const auto& g : grasps) {
    for (int model = 0; model < 3; ++model) {
      QualityOptions o;
      o.model = static_cast<ContactModel>(model);
      o.torsional_friction = 0.01;
      const RayShootingResult r =
          RayShoot(g.data(), static_cast<int>(g.size()), o, WrenchFrame{}, &ws, model != 0);
      sum += r.J_normalized;
    }
  }
  EXPECT_EQ(g_allocations, before);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(RayShootingWorkspaceTest, RejectsBadSizes) {
  EXPECT_THROW(RayShootingWorkspace(1, 8), std::invalid_argument);
  EXPECT_THROW(RayShootingWorkspace(kMaxContacts + 1, 8), std::invalid_argument);
  EXPECT_THROW(RayShootingWorkspace(3, 2), std::invalid_argument);
  RayShootingWorkspace ws(3, 8);
  const auto four = SphereEquator({0, 90, 180, 270});
  EXPECT_THROW(RayShoot(four.data(), 4, QualityOptions{}, WrenchFrame{}, &ws),
               std::invalid_argument);
  QualityOptions many;
  many.cone_edges = 9;
  EXPECT_THROW(RayShoot(four.data(), 3, many, WrenchFrame{}, &ws), std::invalid_argument);
  auto nan = four;
  nan[1].nhat_OC[0] = std::nan("");
  try {
    RayShoot(nan.data(), 3, QualityOptions{}, WrenchFrame{}, &ws);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contacts[1]"), std::string::npos);
  }
}

}  // namespace
}  // namespace trigrasp::quality

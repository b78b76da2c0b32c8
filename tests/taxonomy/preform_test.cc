// Preforms on analytic primitives: every (type, primitive) pair gives finger-prints on the virtual
// surface, contacts on the real surface with inward unit normals, and the expected force-closure
// verdict; the ray geometry matches its definition; the contact-point Jacobian matches finite
// differences; the wrist-pose seed recovers a known transform.

#include "taxonomy/preform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "quality/grasp_quality.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::taxonomy {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The four primitives of the issue, sizes a Barrett hand spans.
std::vector<std::string> Specs() {
  return {"box:0.06,0.04,0.2", "sphere:0.035", "cylinder:0.03,0.12", "cone:0.04,0.01,0.15"};
}

quality::GraspQuality Evaluate(
    const meshes::ObjectModel& object, const PreformContacts& c, double mu = 0.5,
    quality::ContactModel model = quality::ContactModel::kPointWithFriction) {
  std::vector<quality::Contact> contacts;
  for (int i = 0; i < c.count; ++i) contacts.push_back(c.contacts[i].contact);
  quality::QualityOptions o;
  o.friction = mu;
  o.model = model;
  quality::WrenchFrame f;
  f.center = object.center();
  f.torque_scale = object.torque_scale();
  return quality::EvaluateGraspQuality(contacts, o, f);
}

TEST(GraspTypeTest, NamesRoundTripAndTable2) {
  for (GraspType t : AllGraspTypes()) {
    EXPECT_EQ(ParseGraspType(GraspTypeName(t)), t);
  }
  EXPECT_FALSE(ParseGraspType("Pinch").has_value());
  EXPECT_FALSE(ParseGraspType("").has_value());
  using G = GraspType;
  EXPECT_EQ(AllowedGraspTypes(meshes::Box{}), (std::vector<G>{G::kPinch, G::kThumbSupportedPinch}));
  EXPECT_EQ(AllowedGraspTypes(meshes::Sphere{}),
            (std::vector<G>{G::kSpherical, G::kPalmSupportedPinch}));
  EXPECT_EQ(AllowedGraspTypes(meshes::Cylinder{}).size(), 4u);
  EXPECT_EQ(AllowedGraspTypes(meshes::Cone{}),
            (std::vector<G>{G::kSpherical, G::kPalmSupportedPinch}));
  EXPECT_FALSE(IsAllowed(G::kPinch, meshes::Sphere{}));
  EXPECT_EQ(Preform::NumVariants(G::kPinch, meshes::Sphere{}), 0);
}

TEST(PreformTest, RejectsDisallowedTypeAndBadVariant) {
  const meshes::Primitive sphere = meshes::ParsePrimitiveSpec("sphere:0.035");
  EXPECT_THROW(Preform(GraspType::kPinch, sphere, 0), std::invalid_argument);
  EXPECT_THROW(Preform(GraspType::kSpherical, sphere, 1), std::invalid_argument);
  const Preform p(GraspType::kSpherical, sphere, 0);
  PreformRays rays;
  EXPECT_THROW(p.ComputeRays(PreformVector::Zero(2), &rays), std::invalid_argument);
}

// Every pair, every variant, central theta: contacts on the exact surface, unit inward normals,
// and force closure at mu = 0.5 for every variant whose rays all hit.
TEST(PreformTest, CentralParametersOnEveryPair) {
  for (const std::string& spec : Specs()) {
    const meshes::Primitive prim = meshes::ParsePrimitiveSpec(spec);
    const meshes::ObjectModel object = meshes::ObjectModel::FromPrimitive(prim, spec);
    for (GraspType type : AllowedGraspTypes(prim.shape)) {
      int ok_variants = 0;
      for (int v = 0; v < Preform::NumVariants(type, prim.shape); ++v) {
        SCOPED_TRACE(spec + " " + std::string(GraspTypeName(type)) + " variant " +
                     std::to_string(v));
        const Preform preform(type, prim, v);
        const PreformVector theta = preform.central();
        for (int k = 0; k < preform.num_params(); ++k) {
          EXPECT_LE(preform.lower()[k], theta[k]);
          EXPECT_GE(preform.upper()[k], theta[k]);
        }
        PreformContacts c;
        if (preform.ComputeContacts(object, theta, &c) != PreformStatus::kOk) continue;
        ++ok_variants;
        ASSERT_EQ(c.count, type == GraspType::kPalmSupportedPinch ? 4 : 3);
        for (int i = 0; i < c.count; ++i) {
          const quality::Contact& k = c.contacts[i].contact;
          const meshes::SignedDistanceResult sd = meshes::PrimitiveSignedDistance(prim, k.p_OC);
          // Exact analytic intersection: only rounding error (~1e-16 x size) remains.
          EXPECT_LT(std::abs(sd.distance), 1e-6);
          // Unit normal, pointing into the object: opposite the outward distance gradient.
          EXPECT_NEAR(k.nhat_OC.norm(), 1.0, 1e-12);
          EXPECT_LT(k.nhat_OC.dot(sd.gradient), -0.999);
          // The finger-print is never inside the virtual (here: the same) primitive; the ray
          // starts outside it. (Finger-prints of cap contacts lie on the cap's plane, which may
          // extend beyond a narrow cap's rim.)
          EXPECT_GT(meshes::PrimitiveSignedDistance(prim, c.rays.rays[i].p_OS).distance, -1e-9);
          EXPECT_GT(meshes::PrimitiveSignedDistance(prim, c.rays.rays[i].origin).distance, 0.0);
        }
        EXPECT_TRUE(Evaluate(object, c).force_closure);
      }
      // Each type has at least one variant that fits these sizes.
      EXPECT_GE(ok_variants, 1) << spec << " " << GraspTypeName(type);
    }
  }
}

// Spherical on a sphere: three contacts 120 degrees apart at depth R (the equator) with
// normals through the centre; force closure with friction, not without (3 frictionless
// contacts span at most 3 of the 6 wrench dimensions).
TEST(PreformTest, SphericalOnSphereGeometry) {
  const double R = 0.035;
  const meshes::Primitive prim = meshes::ParsePrimitiveSpec("sphere:0.035");
  const meshes::ObjectModel object = meshes::ObjectModel::FromPrimitive(prim, "sphere");
  const Preform preform(GraspType::kSpherical, prim, 0);
  PreformContacts c;
  ASSERT_EQ(preform.ComputeContacts(object, preform.central(), &c), PreformStatus::kOk);
  const Eigen::Vector3d approach = c.rays.R_OG.col(2);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d p = c.contacts[i].contact.p_OC;
    EXPECT_NEAR(p.norm(), R, 1e-12);
    EXPECT_NEAR(p.dot(approach), 0.0, 1e-12);  // depth R from the top pole: the equator plane
    EXPECT_NEAR(c.contacts[i].contact.nhat_OC.dot(-p / R), 1.0, 1e-12);
    const Eigen::Vector3d q = c.contacts[(i + 1) % 3].contact.p_OC;
    EXPECT_NEAR(std::acos(p.dot(q) / (R * R)), 2 * kPi / 3, 1e-9);
  }
  EXPECT_TRUE(Evaluate(object, c).force_closure);
  EXPECT_FALSE(Evaluate(object, c, 0.0, quality::ContactModel::kFrictionless).force_closure);
  // F3 on +y_G, F1 on the -x_G side (unmirrored hand), F2 on +x_G.
  EXPECT_GT(c.contacts[2].contact.p_OC.dot(c.rays.R_OG.col(1)), 0.0);
  EXPECT_LT(c.contacts[0].contact.p_OC.dot(c.rays.R_OG.col(0)), 0.0);
  EXPECT_GT(c.contacts[1].contact.p_OC.dot(c.rays.R_OG.col(0)), 0.0);
}

// Pinch on a box across two opposite faces: F1, F2 on one face, F3 on the opposite one, normals
// exactly opposite, F1-F2 distance = spread; force closure at mu = 0.5.
TEST(PreformTest, PinchOnBoxAcrossOppositeFaces) {
  const meshes::Primitive prim = meshes::ParsePrimitiveSpec("box:0.1,0.12,0.14");
  const meshes::ObjectModel object = meshes::ObjectModel::FromPrimitive(prim, "box");
  for (int v = 0; v < Preform::NumVariants(GraspType::kPinch, prim.shape); ++v) {
    const Preform preform(GraspType::kPinch, prim, v);
    PreformContacts c;
    ASSERT_EQ(preform.ComputeContacts(object, preform.central(), &c), PreformStatus::kOk) << v;
    const Eigen::Vector3d n1 = c.contacts[0].contact.nhat_OC;
    EXPECT_NEAR(n1.dot(c.contacts[1].contact.nhat_OC), 1.0, 1e-12);
    EXPECT_NEAR(n1.dot(c.contacts[2].contact.nhat_OC), -1.0, 1e-12);
    const double spread = preform.central()[2];
    EXPECT_NEAR((c.contacts[0].contact.p_OC - c.contacts[1].contact.p_OC).norm(), spread, 1e-12);
    const quality::GraspQuality q = Evaluate(object, c);
    EXPECT_TRUE(q.force_closure) << v;
    EXPECT_GT(q.J, 0.0);
  }
}

// Rays on a mesh that lies strictly inside the virtual primitive still hit (from outside), and
// rays that run past a smaller object miss and are reported.
TEST(PreformTest, RealMeshInsideVirtualPrimitive) {
  const meshes::Primitive virt = meshes::ParsePrimitiveSpec("cylinder:0.03,0.12");
  const meshes::Primitive real = meshes::ParsePrimitiveSpec("cylinder:0.027,0.11");
  const meshes::ObjectModel mesh =
      meshes::ObjectModel::FromMesh(meshes::Tessellate(real, 96), "cylinder mesh");
  const Preform preform(GraspType::kSpherical, virt, 0);
  PreformContacts c;
  ASSERT_EQ(preform.ComputeContacts(mesh, preform.central(), &c), PreformStatus::kOk);
  for (int i = 0; i < 3; ++i) {
    // The tessellation's flat facets lie within r (1 - cos(pi / 96)) = 14 um inside the circle.
    EXPECT_NEAR(c.contacts[i].contact.p_OC.head<2>().norm(), 0.027, 2e-5);
    EXPECT_GT(c.contacts[i].hit.t, 0.003 - 1e-9);  // 3 mm gap + the ray margin
  }
  const meshes::ObjectModel tiny =
      meshes::ObjectModel::FromPrimitive(meshes::ParsePrimitiveSpec("sphere:0.005"), "tiny");
  const Preform wide(GraspType::kPinch, virt, 0);
  EXPECT_EQ(wide.ComputeContacts(tiny, wide.central(), &c), PreformStatus::kRayMissed);
  EXPECT_GE(c.failed_ray, 0);
}

// The contact-point Jacobian (plane formula) against central differences of the contacts.
TEST(PreformTest, ContactPointJacobianMatchesFiniteDifferences) {
  for (const std::string& spec : Specs()) {
    const meshes::Primitive prim = meshes::ParsePrimitiveSpec(spec);
    const meshes::ObjectModel object = meshes::ObjectModel::FromPrimitive(prim, spec);
    for (const Preform& preform : MakePreforms(prim, {}, HandLayout{})) {
      // Central values nudged off symmetric points.
      PreformVector theta = preform.central();
      for (int k = 0; k < theta.size(); ++k) {
        theta[k] += 0.013 * (preform.upper()[k] - preform.lower()[k]);
      }
      theta = preform.Clamp(theta);
      PreformContacts c;
      if (preform.ComputeContacts(object, theta, &c) != PreformStatus::kOk) continue;
      std::array<PreformJacobian, kMaxPreformContacts> J;
      preform.ContactPointJacobians(theta, c, &J);
      for (int k = 0; k < preform.num_params(); ++k) {
        const double h = 1e-6 * std::max(preform.upper()[k] - preform.lower()[k], 1e-3);
        PreformVector tp = theta, tm = theta;
        tp[k] += h;
        tm[k] -= h;
        PreformContacts cp, cm;
        ASSERT_EQ(preform.ComputeContacts(object, tp, &cp), PreformStatus::kOk);
        ASSERT_EQ(preform.ComputeContacts(object, tm, &cm), PreformStatus::kOk);
        for (int i = 0; i < c.count; ++i) {
          const Eigen::Vector3d fd =
              (cp.contacts[i].contact.p_OC - cm.contacts[i].contact.p_OC) / (2 * h);
          // Central differences: O(h^2 p''') truncation; a 1e-5 m/unit tolerance is far below
          // the derivatives (~1e-2 .. 1e-1) and above the truncation on these curvatures.
          EXPECT_LT((J[i].col(k) - fd).norm(), 1e-5 + 1e-4 * fd.norm())
              << spec << " " << GraspTypeName(preform.type()) << " v" << preform.variant()
              << " param " << preform.parameters()[k].name << " contact " << i;
        }
      }
    }
  }
}

// The seed recovers a known rigid transform exactly when the nominal pads are its preimage.
TEST(PreformTest, SeedWristPoseRecoversTransform) {
  const meshes::Primitive prim = meshes::ParsePrimitiveSpec("sphere:0.04");
  const meshes::ObjectModel object = meshes::ObjectModel::FromPrimitive(prim, "sphere");
  const Preform preform(GraspType::kPalmSupportedPinch, prim, 0);
  PreformContacts c;
  ASSERT_EQ(preform.ComputeContacts(object, preform.central(), &c), PreformStatus::kOk);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
  std::array<Eigen::Vector3d, 5> nominal;
  for (int i = 0; i < c.count; ++i) nominal[i] = X.inverse() * c.contacts[i].contact.p_OC;
  nominal[c.count] = X.inverse() * c.rays.p_O_palm;
  const Eigen::Isometry3d got = Preform::SeedWristPose(c, nominal, c.count + 1);
  EXPECT_LT((got.matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

// Hand layout of the bundled Barrett hands: at spread 0 the F1 and F2 fingertips are side by
// side, about the 50 mm between the spread axes (+-25 mm) apart; bh282 has F3 at +y and F1 at -x
// (kinematics/hands/SOURCES.md), i.e. it is not mirrored.
TEST(PreformTest, BarrettHandLayout) {
  for (const char* name : {"barrett8", "bh282"}) {
    const kinematics::HandModel hand = kinematics::LoadHand(name);
    const HandLayout layout = ComputeHandLayout(hand);
    EXPECT_NEAR(layout.finger_separation, 0.05, 0.01) << name;
    EXPECT_FALSE(layout.mirrored) << name;
    // 0.65 x the distance from the thumb's proximal joint to its tip pad at q = 0: the pad sits
    // on the distal link, beyond the 0.07 m proximal link and within A2 + A3 = 0.12 m.
    EXPECT_GT(layout.max_depth, 0.65 * 0.07) << name;
    EXPECT_LT(layout.max_depth, 0.65 * 0.12) << name;
  }
}

}  // namespace
}  // namespace trigrasp::taxonomy

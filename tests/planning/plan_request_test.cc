// The plan request: what MakePlanRequest fills in, and the one validation of the fields both
// planners share (PlanRequest::IsValid), each message naming its field.

#include "planning/plan_request.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "meshes/primitive_fit.h"
#include "meshes/triangle_mesh.h"
#include "tests/planning/planning_test_util.h"

namespace trigrasp::planning {
namespace {

using testing::Barrett8;

TEST(PlanRequestTest, AnalyticObjectIsItsOwnPrimitiveWithFitScoreOne) {
  const meshes::ObjectModel box = meshes::LoadObject("box:0.06,0.04,0.2");
  const PlanRequest r = MakePlanRequest(box, Barrett8());
  EXPECT_EQ(r.object, &box);
  EXPECT_EQ(r.hand, &Barrett8());
  EXPECT_EQ(meshes::PrimitiveName(r.virtual_primitive.shape), "box");
  EXPECT_EQ(r.fit_score, 1.0);
  // The table plane is the box's bottom face (height 0.2 centred at the origin), off by default.
  EXPECT_EQ(r.acceptance.z_table, -0.1);
  EXPECT_FALSE(r.acceptance.table);
  // Table 2 for a box, in its order.
  EXPECT_EQ(r.GraspTypesToTry(), taxonomy::AllowedGraspTypes(r.virtual_primitive.shape));
  std::string error;
  EXPECT_TRUE(r.IsValid(&error)) << error;
}

TEST(PlanRequestTest, MeshObjectGetsTheBestEnclosingFit) {
  const meshes::ObjectModel cup = meshes::LoadObject("cup");
  const PlanRequest r = MakePlanRequest(cup, Barrett8());
  const meshes::FitResult fit = meshes::FitPrimitive(cup);  // the same deterministic fit
  EXPECT_EQ(meshes::PrimitiveName(r.virtual_primitive.shape),
            meshes::PrimitiveName(fit.best.shape));
  EXPECT_EQ(r.fit_score, fit.fit_score);
  EXPECT_EQ(r.acceptance.z_table, cup.bounds().min().z());
}

TEST(PlanRequestTest, GraspTypesAreCheckedAgainstTableTwo) {
  const meshes::ObjectModel sphere = meshes::LoadObject("sphere:0.04");
  const PlanRequest r = MakePlanRequest(sphere, Barrett8(), {taxonomy::GraspType::kSpherical});
  EXPECT_EQ(r.GraspTypesToTry(), std::vector<taxonomy::GraspType>{taxonomy::GraspType::kSpherical});
  try {
    MakePlanRequest(sphere, Barrett8(), {taxonomy::GraspType::kPinch});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    // The message the command line prints (after its flag name).
    EXPECT_EQ(std::string(e.what()),
              "grasp_types: pinch is not allowed for the object's primitive (sphere, paper "
              "Table 2)");
  }
}

TEST(PlanRequestTest, UnfittableObjectIsNamed) {
  // One triangle: no volume to enclose.
  meshes::TriangleMesh mesh;
  mesh.vertices.resize(3, 3);
  mesh.vertices << 0, 0.1, 0, 0, 0, 0.1, 0, 0, 0;
  mesh.triangles.resize(3, 1);
  mesh.triangles << 0, 1, 2;
  const meshes::ObjectModel flat = meshes::ObjectModel::FromMesh(mesh, "flat.obj");
  try {
    MakePlanRequest(flat, Barrett8());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("object 'flat.obj': ", 0), 0u) << e.what();
  }
}

TEST(PlanRequestTest, EveryBadFieldIsNamed) {
  const meshes::ObjectModel box = meshes::LoadObject("box:0.06,0.04,0.2");
  const PlanRequest good = MakePlanRequest(box, Barrett8());
  auto expect_invalid = [](const PlanRequest& r, const std::string& prefix) {
    std::string error;
    EXPECT_FALSE(r.IsValid(&error)) << prefix;
    EXPECT_EQ(error.rfind(prefix, 0), 0u) << error;
    EXPECT_FALSE(r.IsValid(nullptr));
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PlanRequest r = good;
  r.object = nullptr;
  expect_invalid(r, "object: missing");
  r = good;
  r.hand = nullptr;
  expect_invalid(r, "hand: missing");
  r = good;
  r.fit_score = nan;
  expect_invalid(r, "fit_score: ");
  r = good;
  r.quality.friction = -0.5;
  expect_invalid(r, "friction: ");
  r = good;
  r.quality.cone_edges = 2;
  expect_invalid(r, "cone_edges: ");
  r = good;
  r.acceptance.max_penetration_m = nan;
  expect_invalid(r, "acceptance.max_penetration_m");
  r = good;
  r.budget.time_limit_ms = -1;
  expect_invalid(r, "time_limit_ms: ");
  r = good;
  r.budget.time_limit_ms = std::numeric_limits<double>::infinity();
  expect_invalid(r, "time_limit_ms: ");
  r = good;
  r.budget.max_evaluations = -3;
  expect_invalid(r, "max_evaluations: ");
  r = good;
  r.grasp_types = {taxonomy::GraspType::kSpherical};  // Table 2: not for a box
  expect_invalid(r, "grasp_types: spherical is not allowed");
}

}  // namespace
}  // namespace trigrasp::planning

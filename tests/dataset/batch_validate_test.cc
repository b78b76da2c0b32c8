// trigrasp batch --validate: every grasp of a file carries the verdict and the largest push held
// that physics::RunPushLadder gives the same grasp (wrist pose and joints as stored), replayed
// here on its own.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <string>

#include "dataset/batch.h"
#include "dataset/grasp_file.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "physics/physics_object.h"
#include "physics/push_ladder.h"

namespace trigrasp::dataset {
namespace {

namespace fs = std::filesystem;

TEST(BatchValidate, VerdictsAreThePushLadders) {
  const fs::path out = fs::path(TRIGRASP_BINARY_DIR) / "dataset_test_tmp" / "batch_validate";
  fs::remove_all(out);
  BatchOptions o;
  o.out_dir = out.string();
  o.planner.planner = planning::PlannerKind::kRandom;
  o.num_grasps = 2;
  o.seed = 3;
  o.threads = 1;
  o.validate = true;
  const BatchSummary s = RunBatch(ExpandObjects({"sphere:0.04"}), o);
  ASSERT_EQ(s.index.size(), 1u);
  ASSERT_EQ(s.index[0].status, "success") << s.index[0].reason;
  const GraspFile f = ReadGraspFile((out / s.index[0].file).string());
  ASSERT_EQ(f.grasps.size(), 2u);

  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  const physics::PhysicsObject body = physics::MakePhysicsObject(meshes::LoadObject("sphere:0.04"));
  for (const GraspRecord& g : f.grasps) {
    ASSERT_TRUE(g.physics.has_value());
    // The stored pose (position + unit quaternion): equal to the planned one to rounding.
    Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
    X_OH.translation() = g.p_OH;
    X_OH.linear() = Eigen::Quaterniond(g.quaternion_wxyz[0], g.quaternion_wxyz[1],
                                       g.quaternion_wxyz[2], g.quaternion_wxyz[3])
                        .toRotationMatrix();
    const physics::PushLadderResult r = physics::RunPushLadder(hand, body, X_OH, g.joints);
    EXPECT_EQ(g.physics->held, r.held);
    EXPECT_EQ(g.physics->max_push_held_g, r.max_push_held_g);
    EXPECT_EQ(g.physics->failed_phase, r.held ? "" : physics::PhaseName(r.failed_phase));
  }
}

}  // namespace
}  // namespace trigrasp::dataset

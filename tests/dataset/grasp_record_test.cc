// Records of planned grasps: a real plan of the random planner on a coupled hand (bh282: mimic
// joints, so joint values differ from the planner's dofs) becomes a record whose joints are
// hand.JointValues(q) by URDF name, whose quaternion rebuilds the wrist rotation, and which
// survives the file round trip unchanged.

#include "dataset/grasp_record.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "dataset/grasp_file.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/plan_request.h"
#include "planning/random_planner.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::dataset {
namespace {

TEST(GraspRecord, PlannedGraspOnCoupledHand) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  const kinematics::HandModel hand = kinematics::LoadHand("bh282");
  ASSERT_GT(hand.num_joints(), hand.num_dofs());  // mimic joints exist
  const planning::PlanResult plan = planning::PlanRandom(planning::MakePlanRequest(object, hand));
  ASSERT_EQ(plan.status, planning::PlanStatus::kSuccess) << plan.message;
  const planning::PlannedGrasp& g = *plan.grasp;

  const GraspRecord r = MakeGraspRecord(g, hand);
  EXPECT_EQ(r.type, taxonomy::GraspTypeName(g.type));
  EXPECT_EQ(r.preform, g.preform);
  EXPECT_EQ(r.p_OH, g.X_OH.translation());
  ASSERT_EQ(r.joints.size(), hand.num_joints());
  EXPECT_EQ(r.joints, hand.JointValues(g.q));
  // The quaternion is unit, w >= 0, and gives back the rotation (to rounding: 1e-12).
  EXPECT_NEAR(r.quaternion_wxyz.norm(), 1.0, 1e-15);
  EXPECT_GE(r.quaternion_wxyz[0], 0.0);
  const Eigen::Quaterniond q(r.quaternion_wxyz[0], r.quaternion_wxyz[1], r.quaternion_wxyz[2],
                             r.quaternion_wxyz[3]);
  EXPECT_LE((q.toRotationMatrix() - g.X_OH.linear()).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_EQ(r.contacts.size(), g.contacts.size());
  for (size_t i = 0; i < g.contacts.size(); ++i) {
    EXPECT_EQ(r.contacts[i].finger, g.contacts[i].finger);
    EXPECT_EQ(r.contacts[i].link, g.contacts[i].link);
    EXPECT_EQ(r.contacts[i].p_OC, g.contacts[i].p_OC);
    EXPECT_EQ(r.contacts[i].nhat_OC, g.contacts[i].nhat_OC);
  }
  EXPECT_EQ(r.force_closure, g.quality.force_closure);
  EXPECT_EQ(r.J, g.quality.J);
  EXPECT_EQ(r.J_normalized, g.quality.J_normalized);
  EXPECT_EQ(r.epsilon, g.quality.epsilon);
  EXPECT_EQ(r.volume, g.quality.volume);
  EXPECT_EQ(r.max_penetration_m, g.max_penetration_m);
  EXPECT_EQ(r.max_reach_error_m, g.max_reach_error_m);
  EXPECT_FALSE(r.physics.has_value());

  GraspFile f;
  f.object_source = object.source();
  f.object_name = "cylinder";
  f.object_center = object.center();
  f.object_torque_scale = object.torque_scale();
  f.hand = "bh282";
  f.planner = "random";
  f.status = std::string(planning::PlanStatusName(plan.status));
  f.message = plan.message;
  f.joint_names = hand.joint_names();
  f.grasps = {r};
  const std::filesystem::path dir =
      std::filesystem::path(TRIGRASP_BINARY_DIR) / "dataset_test_tmp" / "record";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "cylinder.bh282.h5").string();
  WriteGraspFile(path, f);
  EXPECT_TRUE(ReadGraspFile(path) == f);
  std::filesystem::remove_all(dir);
}

TEST(GraspRecord, WrongDofCountIsRefused) {
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  planning::PlannedGrasp g;
  g.q = Eigen::VectorXd::Zero(hand.num_dofs() + 1);
  EXPECT_THROW(MakeGraspRecord(g, hand), std::invalid_argument);
}

}  // namespace
}  // namespace trigrasp::dataset

# trigrasp::physics — MuJoCo 2.2.2 replay of planned grasps (`trigrasp validate`, the planner
# benchmark) and the physics model of an object. Without MuJoCo the replay is replaced by
# no_mujoco.cc (MujocoAvailable() false, ValidateGrasp throws).
if(TRIGRASP_WITH_MUJOCO)
  set(TRIGRASP_PHYSICS_REPLAY grasp_validation.cc internal/mujoco_messages.cc)
  set(TRIGRASP_PHYSICS_MUJOCO mujoco::mujoco)
else()
  set(TRIGRASP_PHYSICS_REPLAY no_mujoco.cc)
  set(TRIGRASP_PHYSICS_MUJOCO)
endif()
trigrasp_library(physics
  SOURCES
    physics_object.cc
    push_ladder.cc
    validation_model.cc
    ${TRIGRASP_PHYSICS_REPLAY}
  DEPS Eigen3::Eigen trigrasp::kinematics trigrasp::meshes
  PRIVATE_DEPS ${TRIGRASP_PHYSICS_MUJOCO})

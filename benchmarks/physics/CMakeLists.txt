# trigrasp_physics: MuJoCo 2.2.2 replay of planned grasps (`trigrasp validate`, planner benchmark).
# Needs the hand model (kinematics) and the object model (meshes).
if(TARGET trigrasp_kinematics AND TARGET trigrasp_meshes)
  trigrasp_library(physics
    SOURCES
      grasp_validation.cc
      physics_object.cc
      internal/mujoco_messages.cc
    DEPS trigrasp::kinematics trigrasp::meshes Eigen3::Eigen
    PRIVATE_DEPS mujoco::mujoco)
endif()

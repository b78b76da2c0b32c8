# trigrasp::taxonomy — grasp types (paper Table 2), preformed grasps (theta -> finger rays ->
# contacts -> IK seed), the shared planned-grasp types and acceptance check, and the paper's
# random re-sampling planner.
if(TARGET trigrasp_meshes AND TARGET trigrasp_kinematics AND TARGET trigrasp_quality)
  trigrasp_library(taxonomy
    SOURCES
      grasp_type.cc
      preform.cc
      grasp.cc
      realize.cc
      random_planner.cc
    DEPS
      Eigen3::Eigen
      trigrasp::meshes
      trigrasp::kinematics
      trigrasp::quality
  )
endif()

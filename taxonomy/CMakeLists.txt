# trigrasp::taxonomy — grasp types (paper Table 2), preformed grasps (theta -> finger rays ->
# contacts on the object) and the hand layout they need.
trigrasp_library(taxonomy
  SOURCES
    grasp_type.cc
    preform.cc
    hand_layout.cc
  DEPS
    Eigen3::Eigen
    trigrasp::meshes
    trigrasp::kinematics
    trigrasp::quality
)

# trigrasp::taxonomy — grasp types (paper Table 2) and preformed grasps (theta -> finger rays ->
# contacts on the object).
trigrasp_library(taxonomy
  SOURCES
    grasp_type.cc
    preform.cc
  DEPS
    Eigen3::Eigen
    trigrasp::meshes
    trigrasp::kinematics
    trigrasp::quality
)

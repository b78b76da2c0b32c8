# trigrasp::planning — the plan request and result types, acceptance, the virtual primitive, the IK
# realisation of preforms, the random re-sampling planner, the optimising planner, and Plan().
trigrasp_library(planning
  SOURCES
    acceptance.cc
    grasp_set.cc
    optimizer.cc
    plan_request.cc
    plan_result.cc
    planner.cc
    random_planner.cc
    realize.cc
    virtual_primitive.cc
  DEPS
    Eigen3::Eigen
    trigrasp::kinematics
    trigrasp::meshes
    trigrasp::opt
    trigrasp::quality
    trigrasp::taxonomy
)

# trigrasp::planning — the plan request and result types, acceptance, the virtual primitive, the IK
# realisation of preforms, the random re-sampling planner, the optimising planner, and Plan().
trigrasp_library(planning
  SOURCES
    acceptance.cc
    grasp_set.cc
    internal/contact_jacobians.cc
    internal/grasp_nlp.cc
    internal/hand_stage.cc
    internal/nlp_polish.cc
    internal/query_budget.cc
    internal/sampler.cc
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
    trigrasp::math
    trigrasp::meshes
    trigrasp::opt
    trigrasp::quality
    trigrasp::taxonomy
)

# trigrasp::opt — the numerical machinery of the optimising planner: NLopt and Ipopt backends, the
# ray-shooting margin NLP and its hand-level problem (wrist pose and joints), wrench jets, NNLS.
trigrasp_library(opt
  SOURCES
    internal/hand_margin_problem.cc
    internal/nnls.cc
    internal/wrench_jet.cc
    ipopt_backend.cc
    margin_nlp.cc
    nlopt_backend.cc
  DEPS
    Eigen3::Eigen
    trigrasp::kinematics
    trigrasp::meshes
  PRIVATE_DEPS
    trigrasp::math
    trigrasp::quality
    PkgConfig::IPOPT
    NLopt::nlopt_cxx
)

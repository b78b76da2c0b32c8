# trigrasp::opt — the numerical machinery of the optimising planner: NLopt and Ipopt backends, the
# ray-shooting margin NLP (any problem that parametrises contacts), wrench jets, NNLS.
trigrasp_library(opt
  SOURCES
    internal/nnls.cc
    internal/wrench_jet.cc
    ipopt_backend.cc
    margin_nlp.cc
    nlopt_backend.cc
  DEPS
    Eigen3::Eigen
    trigrasp::quality
  PRIVATE_DEPS
    trigrasp::math
    PkgConfig::IPOPT
    NLopt::nlopt_cxx
)

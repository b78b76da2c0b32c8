# trigrasp::opt — grasp synthesis by optimisation: NLopt stage over preform parameters, Ipopt
# stage over wrist pose and joints (the ray-shooting margin NLP), BestGrasp().
set(TRIGRASP_OPT_SOURCES
  internal/wrench_jet.cc
  internal/nnls.cc
  margin_nlp.cc
  ipopt_backend.cc
  nlopt_backend.cc
)
set(TRIGRASP_OPT_DEPS Eigen3::Eigen)
# BestGrasp and the hand-level NLP need the taxonomy (and through it meshes, kinematics, quality).
if(TARGET trigrasp_taxonomy)
  list(APPEND TRIGRASP_OPT_SOURCES internal/hand_margin_problem.cc synthesis.cc)
  list(APPEND TRIGRASP_OPT_DEPS trigrasp::taxonomy)
endif()
trigrasp_library(opt
  SOURCES ${TRIGRASP_OPT_SOURCES}
  DEPS ${TRIGRASP_OPT_DEPS}
  PRIVATE_DEPS PkgConfig::IPOPT NLopt::nlopt_cxx
)

# trigrasp::math — header-only 3-D helpers at the bottom of the dependency graph.
trigrasp_library(math INTERFACE DEPS Eigen3::Eigen)

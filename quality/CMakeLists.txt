# trigrasp::quality — contacts, friction cones, wrench space, ray-shooting J (LP fast path and
# Qhull reference), Ferrari-Canny epsilon and hull volume.
trigrasp_library(quality
  SOURCES
    contact.cc
    friction_cone.cc
    grasp_wrench_space.cc
    ray_shooting.cc
    qhull_reference.cc
    grasp_quality.cc
  DEPS Eigen3::Eigen
  PRIVATE_DEPS Qhull::qhullcpp Qhull::qhull_r)
# Qhull's C++ headers do not compile as C++20 with GCC 12 (toolchain.md): pin this file.
set_source_files_properties(qhull_reference.cc PROPERTIES COMPILE_OPTIONS "-std=c++17")

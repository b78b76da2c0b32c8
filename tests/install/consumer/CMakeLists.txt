# A project of its own that uses an installed trigrasp (tests/install/install_test.sh builds it).
cmake_minimum_required(VERSION 3.22)
project(trigrasp_consumer LANGUAGES C CXX)
find_package(trigrasp 0.1 REQUIRED)
add_executable(plan_bundled_object plan_bundled_object.cc)
target_link_libraries(plan_bundled_object PRIVATE trigrasp::planning)

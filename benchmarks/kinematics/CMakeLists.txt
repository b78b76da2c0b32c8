trigrasp_benchmark(kinematics_benchmark SOURCES kinematics_benchmark.cc
  DEPS trigrasp::kinematics trigrasp::meshes trigrasp_benchmark_main)
# Every hand over the bundled objects (plans + MuJoCo replay): benchmarks/results/hands.md.
if(TRIGRASP_WITH_MUJOCO)
  add_executable(hands_benchmark hands_benchmark.cc)
  target_include_directories(hands_benchmark PRIVATE ${TRIGRASP_SOURCE_ROOT})
  target_link_libraries(hands_benchmark PRIVATE trigrasp::planning trigrasp::physics
                        trigrasp::json trigrasp_bench_common CLI11::CLI11)
endif()

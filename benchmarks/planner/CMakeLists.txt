# Planner benchmark (optimiser vs random re-sampling, physics replay) and scaling benchmarks.
# Needs the optimiser's BestGrasp (opt/synthesis.h) and the random planner.
if(TARGET trigrasp_opt AND TARGET trigrasp_taxonomy AND TARGET trigrasp_physics
   AND EXISTS ${TRIGRASP_SOURCE_ROOT}/opt/synthesis.h
   AND EXISTS ${TRIGRASP_SOURCE_ROOT}/taxonomy/random_planner.h)
  add_executable(planner_benchmark planner_benchmark.cc)
  target_include_directories(planner_benchmark PRIVATE ${TRIGRASP_SOURCE_ROOT})
  target_link_libraries(planner_benchmark PRIVATE trigrasp::opt trigrasp::taxonomy
                        trigrasp::physics CLI11::CLI11)
  target_compile_definitions(planner_benchmark PRIVATE TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}")
endif()

if(TARGET trigrasp_meshes AND TARGET trigrasp_quality)
  trigrasp_benchmark(scaling_benchmark
    SOURCES scaling_benchmark.cc
    DEPS trigrasp::meshes trigrasp::quality benchmark::benchmark_main Threads::Threads)
endif()

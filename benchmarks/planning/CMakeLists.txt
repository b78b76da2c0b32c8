# Benchmarks of planning/: the IK realisation and a random-planner query (planning_benchmark), the
# optimiser against the random planner per object (optimizer_benchmark), and the planner
# benchmark (both planners on every bundled object, every accepted grasp replayed in MuJoCo).
trigrasp_benchmark(planning_benchmark SOURCES planning_benchmark.cc
  DEPS trigrasp::planning benchmark::benchmark_main)
add_library(trigrasp_bench_common STATIC bench_common.cc)
target_include_directories(trigrasp_bench_common PUBLIC ${TRIGRASP_SOURCE_ROOT})
target_link_libraries(trigrasp_bench_common PUBLIC trigrasp::meshes)
target_compile_definitions(trigrasp_bench_common PRIVATE
  TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}")
trigrasp_benchmark(optimizer_benchmark SOURCES optimizer_benchmark.cc
  DEPS trigrasp::planning trigrasp_bench_common CLI11::CLI11)
# Optimiser (per --stages variant) vs random at equal wall-time and evaluation budgets.
trigrasp_benchmark(budget_benchmark SOURCES budget_benchmark.cc
  DEPS trigrasp::planning trigrasp_bench_common CLI11::CLI11)
if(TRIGRASP_WITH_MUJOCO)
  add_executable(planner_benchmark planner_benchmark.cc)
  target_include_directories(planner_benchmark PRIVATE ${TRIGRASP_SOURCE_ROOT})
  target_link_libraries(planner_benchmark PRIVATE trigrasp::planning trigrasp::physics
                        trigrasp_bench_common CLI11::CLI11)
endif()

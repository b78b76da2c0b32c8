# Tests of planning/: the request, the front door, acceptance, realisation by closing, the random
# planner, the optimiser; two threads planning at once on shared models (scripts/tsan runs the
# concurrency tests under TSan).
trigrasp_test(planning_plan_request_test SOURCES plan_request_test.cc DEPS trigrasp::planning)
trigrasp_test(planning_planner_test SOURCES planner_test.cc DEPS trigrasp::planning)
trigrasp_test(planning_plan_messages_test SOURCES plan_messages_test.cc DEPS trigrasp::planning)
trigrasp_test(planning_acceptance_test SOURCES acceptance_test.cc DEPS trigrasp::planning)
trigrasp_test(planning_grasp_set_test SOURCES grasp_set_test.cc DEPS trigrasp::planning)
trigrasp_test(planning_grasp_set_plan_test SOURCES grasp_set_plan_test.cc DEPS trigrasp::planning)
trigrasp_test(planning_random_planner_test SOURCES random_planner_test.cc DEPS trigrasp::planning)
trigrasp_test(planning_random_planner_concurrency_test SOURCES random_planner_concurrency_test.cc
  DEPS trigrasp::planning)
trigrasp_test(planning_optimizer_test SOURCES optimizer_test.cc DEPS trigrasp::planning)
trigrasp_test(planning_optimizer_concurrency_test SOURCES optimizer_concurrency_test.cc
  DEPS trigrasp::planning)

# The planner benchmark in smoke mode (two objects, one seed, short budgets): it must run end to
# end and write its CSV / summary (it exits non-zero when no run was recorded).
if(TRIGRASP_BUILD_BENCHMARKS AND TRIGRASP_WITH_MUJOCO)
  add_test(NAME planner_benchmark_smoke
    COMMAND planner_benchmark --smoke --out ${CMAKE_BINARY_DIR}/results/smoke)
  set_tests_properties(planner_benchmark_smoke PROPERTIES TIMEOUT 900)
endif()
trigrasp_test(planning_grasp_nlp_test SOURCES grasp_nlp_test.cc DEPS trigrasp::planning)
trigrasp_test(planning_close_fingers_test SOURCES close_fingers_test.cc DEPS trigrasp::planning)

# Tests of taxonomy/ (grasp types, preforms, acceptance, random planner) and of `trigrasp plan`.
if(TARGET trigrasp_taxonomy)
  trigrasp_test(taxonomy_preform_test SOURCES preform_test.cc DEPS trigrasp::taxonomy)
  trigrasp_test(taxonomy_random_planner_test SOURCES random_planner_test.cc DEPS trigrasp::taxonomy)
  # Runs the built binary (TRIGRASP_BINARY_DIR/cli/trigrasp).
  trigrasp_test(taxonomy_plan_command_test SOURCES plan_command_test.cc
    DEPS nlohmann_json::nlohmann_json)
  add_dependencies(taxonomy_plan_command_test trigrasp)
  # Two threads planning at once on shared models (issue 9; scripts/tsan runs it under TSan).
  trigrasp_test(taxonomy_random_planner_concurrency_test
    SOURCES random_planner_concurrency_test.cc DEPS trigrasp::taxonomy)
endif()

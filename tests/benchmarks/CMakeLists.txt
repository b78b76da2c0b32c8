# Tests of the physics validation library (benchmarks/physics) and of `trigrasp validate`.
if(TARGET trigrasp_physics)
  add_library(trigrasp_physics_testing STATIC sphere_grasp.cc)
  target_include_directories(trigrasp_physics_testing PUBLIC ${TRIGRASP_SOURCE_ROOT})
  target_link_libraries(trigrasp_physics_testing PUBLIC trigrasp::kinematics)

  trigrasp_test(grasp_validation_test
    SOURCES grasp_validation_test.cc
    DEPS trigrasp::physics trigrasp_physics_testing)
  trigrasp_test(physics_object_test
    SOURCES physics_object_test.cc
    DEPS trigrasp::physics)
endif()

# `trigrasp validate` end to end (runs the built binary).
if(TARGET trigrasp_physics AND TARGET trigrasp)
  trigrasp_test(validate_command_test
    SOURCES validate_command_test.cc
    DEPS trigrasp::physics trigrasp_physics_testing nlohmann_json::nlohmann_json)
  add_dependencies(validate_command_test trigrasp)
endif()

# The planner benchmark in smoke mode (two objects, one seed, short budgets): it must run end to
# end and write its CSV / summary (it exits non-zero when no run was recorded).
if(TARGET planner_benchmark)
  add_test(NAME planner_benchmark_smoke
    COMMAND planner_benchmark --smoke --out ${CMAKE_BINARY_DIR}/results/smoke)
  set_tests_properties(planner_benchmark_smoke PROPERTIES TIMEOUT 900)
endif()

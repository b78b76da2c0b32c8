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

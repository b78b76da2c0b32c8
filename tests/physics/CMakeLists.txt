# Tests of physics/ (the MuJoCo replay and the physics object). sphere_grasp is a planned-looking
# grasp of a sphere, shared with the `trigrasp validate` test.
add_library(trigrasp_physics_testing STATIC sphere_grasp.cc)
target_include_directories(trigrasp_physics_testing PUBLIC ${TRIGRASP_SOURCE_ROOT})
target_link_libraries(trigrasp_physics_testing PUBLIC trigrasp::kinematics)

trigrasp_test(physics_physics_object_test SOURCES physics_object_test.cc DEPS trigrasp::physics)
if(TRIGRASP_WITH_MUJOCO)
  trigrasp_test(physics_grasp_validation_test
    SOURCES grasp_validation_test.cc
    DEPS trigrasp::physics trigrasp_physics_testing)
endif()

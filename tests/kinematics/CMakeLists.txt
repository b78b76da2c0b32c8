trigrasp_test(kinematics_hand_model_test SOURCES hand_model_test.cc DEPS trigrasp::kinematics)
trigrasp_test(kinematics_forward_kinematics_test SOURCES forward_kinematics_test.cc
  DEPS trigrasp::kinematics)
trigrasp_test(kinematics_inverse_kinematics_test SOURCES inverse_kinematics_test.cc
  DEPS trigrasp::kinematics)
# `trigrasp fk` end to end: needs the trigrasp executable.
if(TARGET trigrasp)
  trigrasp_test(kinematics_fk_command_test SOURCES fk_command_test.cc
    DEPS trigrasp::kinematics nlohmann_json::nlohmann_json)
  add_dependencies(kinematics_fk_command_test trigrasp)
endif()
trigrasp_test(kinematics_hand_collision_test SOURCES hand_collision_test.cc
  DEPS trigrasp::kinematics trigrasp::meshes)
trigrasp_test(kinematics_allocation_test SOURCES allocation_test.cc DEPS trigrasp::kinematics)
# Hard limits of hand loading (issue 9, reliability).
trigrasp_test(kinematics_hull_limits_reliability_test SOURCES hull_limits_reliability_test.cc
  DEPS trigrasp::kinematics)

trigrasp_test(kinematics_hand_model_test SOURCES hand_model_test.cc DEPS trigrasp::kinematics)
trigrasp_test(kinematics_hand_description_test SOURCES hand_description_test.cc
  DEPS trigrasp::kinematics nlohmann_json::nlohmann_json)
trigrasp_test(kinematics_forward_kinematics_test SOURCES forward_kinematics_test.cc
  DEPS trigrasp::kinematics)
trigrasp_test(kinematics_inverse_kinematics_test SOURCES inverse_kinematics_test.cc
  DEPS trigrasp::kinematics)
trigrasp_test(kinematics_hand_collision_test SOURCES hand_collision_test.cc
  DEPS trigrasp::kinematics trigrasp::meshes)
trigrasp_test(kinematics_allocation_test SOURCES allocation_test.cc DEPS trigrasp::kinematics)
# Hard limits of the link hulls built when a hand loads.
trigrasp_test(kinematics_hand_model_hulls_test SOURCES hand_model_hulls_test.cc
  DEPS trigrasp::kinematics)
# Forward kinematics against MuJoCo's URDF importer; pads against the link meshes.
trigrasp_test(kinematics_urdf_cross_check_test SOURCES urdf_cross_check_test.cc
  DEPS trigrasp::kinematics trigrasp::meshes mujoco::mujoco)

trigrasp_test(kinematics_hand_model_test SOURCES hand_model_test.cc DEPS trigrasp::kinematics)
trigrasp_test(kinematics_forward_kinematics_test SOURCES forward_kinematics_test.cc
  DEPS trigrasp::kinematics)
trigrasp_test(kinematics_inverse_kinematics_test SOURCES inverse_kinematics_test.cc
  DEPS trigrasp::kinematics)

trigrasp_test(quality_friction_cone_test SOURCES friction_cone_test.cc DEPS trigrasp::quality)
trigrasp_test(quality_ray_shooting_test SOURCES ray_shooting_test.cc DEPS trigrasp::quality)
trigrasp_test(quality_grasp_quality_test SOURCES grasp_quality_test.cc DEPS trigrasp::quality)
trigrasp_test(quality_cross_check_test SOURCES cross_check_test.cc DEPS trigrasp::quality)

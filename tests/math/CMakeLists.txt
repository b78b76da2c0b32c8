trigrasp_test(math_skew_test SOURCES skew_test.cc DEPS trigrasp::math)
trigrasp_test(math_so3_test SOURCES so3_test.cc DEPS trigrasp::math)

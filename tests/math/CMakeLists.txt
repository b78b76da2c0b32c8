trigrasp_test(math_skew_test SOURCES skew_test.cc DEPS trigrasp::math)

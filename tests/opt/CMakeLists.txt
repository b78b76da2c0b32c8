trigrasp_test(opt_margin_nlp_test SOURCES margin_nlp_test.cc DEPS trigrasp::opt)

trigrasp_test(opt_margin_nlp_test SOURCES margin_nlp_test.cc DEPS trigrasp::opt)
# The hand-level NLP at configurations the IK realisation gives (planning::RealizeGrasp).
trigrasp_test(opt_hand_margin_problem_test SOURCES hand_margin_problem_test.cc
  DEPS trigrasp::opt trigrasp::planning)

trigrasp_test(opt_margin_nlp_test SOURCES margin_nlp_test.cc DEPS trigrasp::opt)
# Two threads planning at once on shared models (issue 9; scripts/tsan runs it under TSan).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/best_grasp_concurrency_test.cc AND TARGET trigrasp_taxonomy)
  trigrasp_test(opt_best_grasp_concurrency_test SOURCES best_grasp_concurrency_test.cc
    DEPS trigrasp::opt)
endif()
if(TARGET trigrasp_taxonomy)
  trigrasp_test(opt_synthesis_test SOURCES synthesis_test.cc DEPS trigrasp::opt)
endif()

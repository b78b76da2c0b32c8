# Tests of taxonomy/ (grasp types, preforms, acceptance, random planner) and of `trigrasp plan`.
if(TARGET trigrasp_taxonomy)
  trigrasp_test(taxonomy_preform_test SOURCES preform_test.cc DEPS trigrasp::taxonomy)
endif()

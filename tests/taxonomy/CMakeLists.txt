# Tests of taxonomy/ (grasp types, preforms, acceptance, random planner) and of `trigrasp plan`.
if(TARGET trigrasp_taxonomy)
  trigrasp_test(taxonomy_preform_test SOURCES preform_test.cc DEPS trigrasp::taxonomy)
  trigrasp_test(taxonomy_random_planner_test SOURCES random_planner_test.cc DEPS trigrasp::taxonomy)
endif()

# Tests of taxonomy/: grasp types and preforms.
trigrasp_test(taxonomy_preform_test SOURCES preform_test.cc DEPS trigrasp::taxonomy)

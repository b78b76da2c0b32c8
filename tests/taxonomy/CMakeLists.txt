# Tests of taxonomy/: grasp types and preforms.
trigrasp_test(taxonomy_preform_test SOURCES preform_test.cc DEPS trigrasp::taxonomy)
trigrasp_test(taxonomy_grasp_type_test SOURCES grasp_type_test.cc DEPS trigrasp::taxonomy)

# The private single-node Slurm cluster of scripts/slurm (slurm-wlm + munge from scripts/setup).
add_test(NAME slurm_local_cluster_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/local_cluster_test.sh
                 ${TRIGRASP_SOURCE_ROOT}/scripts/slurm/local-cluster)
set_tests_properties(slurm_local_cluster_test PROPERTIES TIMEOUT 180)

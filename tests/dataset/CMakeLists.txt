# Tests of dataset/ (the HDF5 grasp-file format): C++ round trips and h5py reading a C++ file.
trigrasp_test(dataset_grasp_file_test SOURCES grasp_file_test.cc
  DEPS trigrasp::dataset HDF5::HDF5)
trigrasp_test(dataset_grasp_record_test SOURCES grasp_record_test.cc DEPS trigrasp::dataset)
trigrasp_test(dataset_manifest_test SOURCES manifest_test.cc DEPS trigrasp::dataset)
trigrasp_test(dataset_batch_index_test SOURCES batch_index_test.cc DEPS trigrasp::dataset)
# Batches of primitives on one and two threads (scripts/tsan runs BatchConcurrency under TSan).
trigrasp_test(dataset_batch_test SOURCES batch_test.cc DEPS trigrasp::dataset)

if(TRIGRASP_WITH_MUJOCO)
  trigrasp_test(dataset_batch_validate_test SOURCES batch_validate_test.cc
    DEPS trigrasp::dataset trigrasp::physics)
endif()

# h5py (python3-h5py) reads a file of real planned and physics-replayed grasps (MuJoCo).
if(TRIGRASP_WITH_MUJOCO)
  # Written by C++, compared with the same grasps as contract JSON.
  add_executable(dataset_write_sample_file write_sample_file.cc)
  target_link_libraries(dataset_write_sample_file PRIVATE trigrasp::dataset trigrasp::json
                                                          trigrasp::physics)
  add_test(NAME dataset_h5py_test
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_h5py_layout.py)
  set_tests_properties(dataset_h5py_test PROPERTIES TIMEOUT 600
    ENVIRONMENT "DATASET_SAMPLE_WRITER=$<TARGET_FILE:dataset_write_sample_file>")
endif()

# The command line: kill -9 mid-run and resume; a real 4-task Slurm array job merged (each equal
# to an uninterrupted single-process run, read back with h5py).
add_test(NAME dataset_batch_kill_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/batch_kill_test.sh $<TARGET_FILE:trigrasp>
                 ${CMAKE_CURRENT_SOURCE_DIR}/compare_datasets.py)
set_tests_properties(dataset_batch_kill_test PROPERTIES TIMEOUT 300)
add_test(NAME dataset_slurm_batch_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_batch_test.sh $<TARGET_FILE:trigrasp>
                 ${TRIGRASP_SOURCE_ROOT})
set_tests_properties(dataset_slurm_batch_test PROPERTIES TIMEOUT 300)

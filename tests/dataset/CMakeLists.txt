# Tests of dataset/ (the HDF5 grasp-file format): C++ round trips and h5py reading a C++ file.
trigrasp_test(dataset_grasp_file_test SOURCES grasp_file_test.cc
  DEPS trigrasp::dataset HDF5::HDF5)
trigrasp_test(dataset_grasp_record_test SOURCES grasp_record_test.cc DEPS trigrasp::dataset)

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

# trigrasp::dataset — the HDF5 grasp-dataset format (one file per object and hand), written and
# read through the HDF5 C API.
# The build's git commit, refreshed at every build (only its content change rebuilds).
set(git_commit_header ${CMAKE_CURRENT_BINARY_DIR}/generated/dataset/git_commit.h)
add_custom_target(trigrasp_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${TRIGRASP_SOURCE_ROOT} -DOUTPUT=${git_commit_header}
          -P ${TRIGRASP_SOURCE_ROOT}/cmake/git_commit.cmake
  BYPRODUCTS ${git_commit_header}
  COMMENT "" VERBATIM)

trigrasp_library(dataset
  SOURCES
    batch.cc
    batch_index.cc
    grasp_file.cc
    grasp_record.cc
    manifest.cc
    merge.cc
    versions.cc
    internal/atomic_file.cc
    internal/batch_folder.cc
    internal/hdf5_io.cc
  DEPS
    Eigen3::Eigen
    trigrasp::planning
  PRIVATE_DEPS
    trigrasp::physics
    HDF5::HDF5
    nlohmann_json::nlohmann_json
)
add_dependencies(trigrasp_dataset trigrasp_git_commit)
target_include_directories(trigrasp_dataset PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(trigrasp_dataset PRIVATE TRIGRASP_VERSION="${PROJECT_VERSION}")

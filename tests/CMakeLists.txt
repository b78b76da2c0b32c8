# trigrasp_test(NAME SOURCES ... DEPS ...): one GoogleTest binary, tests discovered by CTest.
function(trigrasp_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${TRIGRASP_SOURCE_ROOT})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}"
    TRIGRASP_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

# Mirrors the library folders.
foreach(dir math quality meshes kinematics taxonomy opt planning dataset physics json cli python install fuzz
        slurm)
  add_subdirectory(${dir})
endforeach()

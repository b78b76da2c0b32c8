# trigrasp_benchmark(NAME SOURCES ... DEPS ...): a Google Benchmark binary.
function(trigrasp_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${TRIGRASP_SOURCE_ROOT})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}")
endfunction()

# Physics validation (MuJoCo) is a library: `trigrasp validate` and the planner benchmark use it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/physics/CMakeLists.txt)
  add_subdirectory(physics)
endif()

if(TRIGRASP_BUILD_BENCHMARKS)
  foreach(dir quality meshes kinematics taxonomy opt planner)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()

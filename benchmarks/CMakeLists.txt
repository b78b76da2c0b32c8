# trigrasp_benchmark(NAME SOURCES ... DEPS ...): a Google Benchmark binary.
function(trigrasp_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${TRIGRASP_SOURCE_ROOT})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}")
endfunction()

add_subdirectory(record)

# Mirrors the library folders; planner/ holds the scaling benchmarks.
foreach(dir quality meshes kinematics taxonomy planning planner dataset)
  add_subdirectory(${dir})
endforeach()

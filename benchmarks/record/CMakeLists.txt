# Results files of the benchmark binaries: the record header (command, commit, machine, load)
# and a Google Benchmark main() with --record=FILE.md.
add_library(trigrasp_benchmark_record STATIC record.cc)
target_include_directories(trigrasp_benchmark_record PUBLIC ${TRIGRASP_SOURCE_ROOT}
                           PRIVATE ${CMAKE_BINARY_DIR}/dataset/generated)
add_dependencies(trigrasp_benchmark_record trigrasp_git_commit)
add_library(trigrasp_benchmark_main STATIC record_main.cc)
target_link_libraries(trigrasp_benchmark_main PUBLIC trigrasp_benchmark_record benchmark::benchmark)

# batch_benchmark: `trigrasp batch` throughput (grasps/s on 1 and 2 threads, with K, with
# --validate) and memory (per worker, a 1,000-object manifest) on the bundled YCB scans; writes
# benchmarks/results/batch.md.
add_executable(batch_benchmark batch_benchmark.cc)
target_include_directories(batch_benchmark PRIVATE ${TRIGRASP_SOURCE_ROOT})
target_link_libraries(batch_benchmark PRIVATE trigrasp::dataset trigrasp::json CLI11::CLI11)
target_compile_definitions(batch_benchmark PRIVATE TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}")

# meshes benchmarks: ray casting (rays/s on the YCB scans), signed distance, fitting; and the
# fit table of the README (`meshes_fit_table`).
# embree: BM_EmbreeIntersect1 times rtcIntersect1 alone (the ceiling of MeshRayCaster::CastRay).
trigrasp_benchmark(meshes_benchmark SOURCES meshes_benchmark.cc DEPS trigrasp::meshes embree trigrasp_benchmark_main)
add_executable(meshes_fit_table fit_table.cc)
target_link_libraries(meshes_fit_table PRIVATE trigrasp::meshes)
target_compile_definitions(meshes_fit_table PRIVATE TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}")
target_link_libraries(meshes_fit_table PRIVATE trigrasp_benchmark_record)

# Benchmarks of taxonomy/: theta -> contacts (analytic and mesh objects), IK realisation, and one
# random-planner query.
if(TARGET trigrasp_taxonomy)
  trigrasp_benchmark(taxonomy_benchmark SOURCES taxonomy_benchmark.cc
    DEPS trigrasp::taxonomy benchmark::benchmark_main)
endif()

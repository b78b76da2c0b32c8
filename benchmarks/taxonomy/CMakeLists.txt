# Benchmark of taxonomy/: theta -> contacts on analytic and mesh objects.
trigrasp_benchmark(taxonomy_benchmark SOURCES taxonomy_benchmark.cc
  DEPS trigrasp::taxonomy trigrasp_benchmark_main)

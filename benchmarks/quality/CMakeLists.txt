trigrasp_benchmark(quality_benchmark SOURCES quality_benchmark.cc
  DEPS trigrasp::quality trigrasp_benchmark_main)

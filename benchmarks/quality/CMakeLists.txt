trigrasp_benchmark(quality_benchmark SOURCES quality_benchmark.cc
  DEPS trigrasp::quality benchmark::benchmark_main)

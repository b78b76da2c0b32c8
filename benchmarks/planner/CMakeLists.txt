# Scaling benchmarks of ray casting and ray shooting (rays/s, contact queries per thread).
trigrasp_benchmark(scaling_benchmark
  SOURCES scaling_benchmark.cc
  DEPS trigrasp::meshes trigrasp::quality benchmark::benchmark_main Threads::Threads)

trigrasp_benchmark(kinematics_benchmark SOURCES kinematics_benchmark.cc
  DEPS trigrasp::kinematics trigrasp::meshes trigrasp_benchmark_main)

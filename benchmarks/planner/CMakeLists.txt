# Scaling benchmarks of ray casting and ray shooting (rays/s, contact queries per thread); with
# --scans, the full-resolution scan scaling (scan_scaling.cc), which runs the trigrasp executable.
trigrasp_benchmark(scaling_benchmark
  SOURCES scaling_benchmark.cc scan_scaling.cc
  DEPS trigrasp::meshes trigrasp::quality trigrasp::kinematics nlohmann_json::nlohmann_json
       Threads::Threads)
target_compile_definitions(scaling_benchmark PRIVATE TRIGRASP_CLI_PATH="$<TARGET_FILE:trigrasp>")

if(TARGET trigrasp_taxonomy)
  trigrasp_benchmark(opt_synthesis_benchmark SOURCES synthesis_benchmark.cc DEPS trigrasp::opt)
endif()

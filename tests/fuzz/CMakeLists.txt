# Fuzz targets. Each target is one <name>_fuzzer.cc defining LLVMFuzzerTestOneInput.
#
# - With TRIGRASP_BUILD_FUZZERS=ON (clang only; scripts/fuzz configures build-fuzz/ so): one
#   libFuzzer binary per target, fuzz_<target>, with ASan + UBSan (the top CMakeLists adds
#   -fsanitize=fuzzer-no-link,address,undefined to every library for coverage).
# - Otherwise (the normal GCC build): fuzz_<target>_replay, a GoogleTest that replays
#   tests/fuzz/corpus/<target>/ and tests/fuzz/crashes/<target>/ through the same function.

set(TRIGRASP_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# trigrasp_fuzz_target(NAME SOURCE DEPS ... [DEFINITIONS ...])
function(trigrasp_fuzz_target name source)
  cmake_parse_arguments(ARG "" "" "DEPS;DEFINITIONS;EXTRA_SOURCES" ${ARGN})
  if(TRIGRASP_BUILD_FUZZERS)
    add_executable(fuzz_${name} ${source} ${ARG_EXTRA_SOURCES})
    target_include_directories(fuzz_${name} PRIVATE ${TRIGRASP_SOURCE_ROOT})
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPS})
    target_compile_definitions(fuzz_${name} PRIVATE ${ARG_DEFINITIONS}
                               TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}")
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    trigrasp_test(fuzz_${name}_replay
      SOURCES ${TRIGRASP_FUZZ_DIR}/replay_test.cc ${source} ${ARG_EXTRA_SOURCES}
      DEPS ${ARG_DEPS})
    target_compile_definitions(fuzz_${name}_replay PRIVATE ${ARG_DEFINITIONS}
                               TRIGRASP_FUZZ_TARGET="${name}")
  endif()
endfunction()

if(TRIGRASP_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TRIGRASP_BUILD_FUZZERS needs clang++ (libFuzzer); see scripts/fuzz")
endif()

foreach(ext obj stl ply)
  trigrasp_fuzz_target(mesh_${ext} ${TRIGRASP_FUZZ_DIR}/mesh_fuzzer.cc
    DEPS trigrasp::meshes DEFINITIONS TRIGRASP_FUZZ_EXT="${ext}")
endforeach()
trigrasp_fuzz_target(primitive_spec ${TRIGRASP_FUZZ_DIR}/primitive_spec_fuzzer.cc
  DEPS trigrasp::meshes)
trigrasp_fuzz_target(fit ${TRIGRASP_FUZZ_DIR}/fit_fuzzer.cc DEPS trigrasp::meshes)

trigrasp_fuzz_target(hand ${TRIGRASP_FUZZ_DIR}/hand_fuzzer.cc DEPS trigrasp::kinematics)

# The quality JSON parser is compiled in directly (trigrasp_json links every library).
trigrasp_fuzz_target(quality_json ${TRIGRASP_FUZZ_DIR}/quality_json_fuzzer.cc
  EXTRA_SOURCES ${TRIGRASP_SOURCE_ROOT}/json/quality_json.cc ${TRIGRASP_SOURCE_ROOT}/json/output.cc
  DEPS trigrasp::quality nlohmann_json::nlohmann_json)

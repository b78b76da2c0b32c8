cmake_minimum_required(VERSION 3.22)
project(trigrasp VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the quality core sits in optimiser inner loops.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRIGRASP_WERROR "Treat warnings as errors (on in CI)" OFF)
option(TRIGRASP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TRIGRASP_BUILD_BENCHMARKS "Build the benchmark binaries" ON)
option(TRIGRASP_BUILD_PYTHON "Build the pybind11 module" ON)
option(TRIGRASP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TRIGRASP_TSAN "Build with ThreadSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(TRIGRASP_WERROR)
  add_compile_options(-Werror)
endif()
if(TRIGRASP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12 with -fsanitize=address reports -Wmaybe-uninitialized false positives inside
  # libstdc++ (std::function in <regex>), which -Werror would turn into build failures.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
  # libstdc++'s checked operator[], front(), back(), ...: an out-of-range index aborts the test
  # instead of reading a neighbour's memory that ASan may not see as invalid.
  add_compile_definitions(_GLIBCXX_ASSERTIONS)
endif()
if(TRIGRASP_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# libFuzzer targets in tests/fuzz (clang only, see scripts/fuzz): coverage + ASan + UBSan everywhere.
option(TRIGRASP_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang++)" OFF)
if(TRIGRASP_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(_GLIBCXX_ASSERTIONS)
endif()

# ---- Dependencies (all from Debian 12 packages; see scripts/setup) ----
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt 2.7 REQUIRED CONFIG PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(fcl 0.7 REQUIRED)
find_package(Qhull 8.0 REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenSSL 3.0 REQUIRED COMPONENTS Crypto)  # SHA-256 of the hand files a plan records
enable_language(C)  # FindHDF5 probes its C component with the C compiler
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)
# MuJoCo is optional: without it trigrasp::physics is built without the replay (ValidateGrasp
# throws, `trigrasp validate` exits 2 saying so) and the physics tests and the planner benchmark
# are left out.
find_package(mujoco 2.2.2 QUIET)
if(mujoco_FOUND)
  set(TRIGRASP_WITH_MUJOCO ON)
else()
  set(TRIGRASP_WITH_MUJOCO OFF)
  message(WARNING "trigrasp: MuJoCo 2.2.2 not found (Debian package libmujoco-dev): building "
                  "without the physics replay; `trigrasp validate` will exit 2, and the replay "
                  "tests and the planner benchmark are not built")
endif()

# Repository root on the include path: includes name the folder ("quality/ray_shooting.h").
set(TRIGRASP_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

# Install layout: libraries, headers under include/trigrasp/<folder>/, the data folder
# share/trigrasp/ (kinematics/hands/, meshes/data/), the package config in lib/cmake/trigrasp/.
include(GNUInstallDirs)
set(TRIGRASP_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/trigrasp)
set(TRIGRASP_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/trigrasp)
set(TRIGRASP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/trigrasp)
# The build tree's data folder: <build>/share/trigrasp links to the source tree's data, so
# programs run from the build tree find it the way installed ones find theirs.
set(TRIGRASP_BUILD_DATADIR ${CMAKE_BINARY_DIR}/share/trigrasp)
foreach(data_dir kinematics/hands meshes/data)
  get_filename_component(parent ${TRIGRASP_BUILD_DATADIR}/${data_dir} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(CREATE_LINK ${TRIGRASP_SOURCE_ROOT}/${data_dir} ${TRIGRASP_BUILD_DATADIR}/${data_dir}
       SYMBOLIC)
  install(DIRECTORY ${TRIGRASP_SOURCE_ROOT}/${data_dir}/
          DESTINATION ${TRIGRASP_INSTALL_DATADIR}/${data_dir})
endforeach()

# trigrasp_library(NAME [INTERFACE] SOURCES ... DEPS ... PRIVATE_DEPS ...): one library per
# folder, aliased trigrasp::NAME; INTERFACE for a header-only one.
function(trigrasp_library name)
  cmake_parse_arguments(ARG "INTERFACE" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(ARG_INTERFACE)
    add_library(trigrasp_${name} INTERFACE)
    add_library(trigrasp::${name} ALIAS trigrasp_${name})
    target_include_directories(trigrasp_${name} INTERFACE
      $<BUILD_INTERFACE:${TRIGRASP_SOURCE_ROOT}> $<INSTALL_INTERFACE:${TRIGRASP_INSTALL_INCLUDEDIR}>)
    target_compile_features(trigrasp_${name} INTERFACE cxx_std_17)
    target_link_libraries(trigrasp_${name} INTERFACE ${ARG_DEPS})
  else()
    add_library(trigrasp_${name} ${ARG_SOURCES})
    add_library(trigrasp::${name} ALIAS trigrasp_${name})
    target_include_directories(trigrasp_${name} PUBLIC
      $<BUILD_INTERFACE:${TRIGRASP_SOURCE_ROOT}> $<INSTALL_INTERFACE:${TRIGRASP_INSTALL_INCLUDEDIR}>)
    target_compile_features(trigrasp_${name} PUBLIC cxx_std_17)
    target_link_libraries(trigrasp_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  endif()
  # Installed as trigrasp::NAME (trigrasp-targets.cmake), headers under include/trigrasp/NAME/.
  set_target_properties(trigrasp_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS trigrasp_${name} EXPORT trigrasp-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${TRIGRASP_INSTALL_INCLUDEDIR}/${name}
          FILES_MATCHING PATTERN "*.h"
          PATTERN "data" EXCLUDE PATTERN "hands" EXCLUDE PATTERN "doc" EXCLUDE
          PATTERN "viewer" EXCLUDE)
endfunction()

# Library folders in dependency order: math; quality, meshes -> kinematics -> taxonomy -> opt ->
# planning -> dataset; physics (kinematics, meshes) and json (the contract documents of all of
# them); then the executable and the Python module on top.
foreach(dir math quality meshes kinematics taxonomy opt planning physics dataset json cli)
  add_subdirectory(${dir})
endforeach()
if(TRIGRASP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# The package config: find_package(trigrasp) in another project gives trigrasp::<library>.
include(CMakePackageConfigHelpers)
install(EXPORT trigrasp-targets NAMESPACE trigrasp:: DESTINATION ${TRIGRASP_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/trigrasp-config.cmake.in
  ${CMAKE_BINARY_DIR}/cmake/trigrasp-config.cmake
  INSTALL_DESTINATION ${TRIGRASP_INSTALL_CMAKEDIR}
  PATH_VARS TRIGRASP_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/trigrasp-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/trigrasp-config.cmake
              ${CMAKE_BINARY_DIR}/cmake/trigrasp-config-version.cmake
        DESTINATION ${TRIGRASP_INSTALL_CMAKEDIR})

if(TRIGRASP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

# Tests last: they may use every target above.
if(TRIGRASP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# The `trigrasp` executable. Each command lives in its own <name>_command.cc (registered in
# commands.cc); JSON conversions of library results live in <name>_json.cc, in the library
# trigrasp_json that the Python module links too.
file(GLOB TRIGRASP_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
file(GLOB TRIGRASP_JSON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_json.cc)

add_library(trigrasp_json STATIC common.cc ${TRIGRASP_JSON_SOURCES})
add_library(trigrasp::json ALIAS trigrasp_json)
target_include_directories(trigrasp_json PUBLIC ${TRIGRASP_SOURCE_ROOT})
target_link_libraries(trigrasp_json PUBLIC nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(trigrasp_json PRIVATE TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}")
# Libraries whose results are converted, whichever exist yet.
foreach(lib quality meshes kinematics taxonomy opt physics)
  if(TARGET trigrasp_${lib})
    target_link_libraries(trigrasp_json PUBLIC trigrasp::${lib})
  endif()
endforeach()

add_executable(trigrasp main.cc commands.cc ${TRIGRASP_CLI_COMMANDS})
target_link_libraries(trigrasp PRIVATE trigrasp_json)
target_compile_definitions(trigrasp PRIVATE TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}")

# The grasp viewer page (three.js bundled at build time) and its writer, in trigrasp_json.
include(${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.cmake)

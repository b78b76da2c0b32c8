# The `trigrasp` executable. Each command lives in its own <name>_command.cc and registers itself
# from main.cc; the command files are picked up here as they are added.
file(GLOB TRIGRASP_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
add_library(trigrasp_cli_common STATIC common.cc)
target_include_directories(trigrasp_cli_common PUBLIC ${TRIGRASP_SOURCE_ROOT})
target_link_libraries(trigrasp_cli_common PUBLIC nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(trigrasp main.cc commands.cc ${TRIGRASP_CLI_COMMANDS})
target_link_libraries(trigrasp PRIVATE trigrasp_cli_common)
target_compile_definitions(trigrasp PRIVATE TRIGRASP_SOURCE_DIR="${TRIGRASP_SOURCE_ROOT}")
# Libraries the commands use, whichever exist yet.
foreach(lib quality meshes kinematics taxonomy opt physics)
  if(TARGET trigrasp_${lib})
    target_link_libraries(trigrasp PRIVATE trigrasp::${lib})
  endif()
endforeach()

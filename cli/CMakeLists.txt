# The `trigrasp` executable. Each command lives in its own <name>_command.cc (registered in
# commands.cc); the documents it prints come from trigrasp::json.
file(GLOB TRIGRASP_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
add_executable(trigrasp main.cc commands.cc common.cc ${TRIGRASP_CLI_COMMANDS})
target_include_directories(trigrasp PRIVATE ${TRIGRASP_SOURCE_ROOT})
target_link_libraries(trigrasp PRIVATE trigrasp::dataset trigrasp::json trigrasp::physics
                      trigrasp::planning
                      CLI11::CLI11)
install(TARGETS trigrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

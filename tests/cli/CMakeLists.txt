# Command-line tests: each runs the built `trigrasp` binary (TRIGRASP_BINARY_DIR/cli/trigrasp)
# or the JSON layer behind a command.
trigrasp_test(cli_quality_command_test SOURCES quality_command_test.cc
  DEPS trigrasp::quality nlohmann_json::nlohmann_json)
add_dependencies(cli_quality_command_test trigrasp)

# Command-line tests: each runs the built `trigrasp` binary (TRIGRASP_BINARY_DIR/cli/trigrasp)
# or the JSON layer behind a command.
trigrasp_test(cli_quality_command_test SOURCES quality_command_test.cc
  DEPS trigrasp::quality nlohmann_json::nlohmann_json)
add_dependencies(cli_quality_command_test trigrasp)

# Viewer page writer (issue 8).
if(TARGET trigrasp_json AND TRIGRASP_VIEWER_AVAILABLE)
  trigrasp_test(cli_viewer_page_writer_test SOURCES viewer_page_writer_test.cc DEPS trigrasp_json)
  # The page in headless Chromium (PNG decoded by the test itself).
  add_test(NAME cli_viewer_page_browser
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/viewer_page_test.py)
  set_tests_properties(cli_viewer_page_browser PROPERTIES TIMEOUT 600
    ENVIRONMENT "TRIGRASP_BIN=$<TARGET_FILE:trigrasp>;TRIGRASP_SOURCE_DIR=${TRIGRASP_SOURCE_ROOT}")
endif()

# Reliability (issue 9, reliability engineer): atomic --out files; hard limits and determinism of
# `trigrasp plan` (registered once the plan command exists).
trigrasp_test(cli_output_files_reliability_test
  SOURCES output_files_reliability_test.cc ${TRIGRASP_SOURCE_ROOT}/cli/common.cc
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(cli_output_files_reliability_test trigrasp)
trigrasp_test(cli_bad_input_reliability_test SOURCES bad_input_reliability_test.cc
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(cli_bad_input_reliability_test trigrasp)

# meshes engineer (issue 3): `trigrasp info` and `trigrasp fit` (contract §4, §6).
trigrasp_test(cli_meshes_commands_test SOURCES meshes_commands_test.cc
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(cli_meshes_commands_test trigrasp)

# The README's 10-line C++ example (issue 8), compiled and run: exit 0 = an accepted grasp.
if(TARGET trigrasp_taxonomy)
  add_executable(cli_readme_example readme_example.cc)
  target_link_libraries(cli_readme_example PRIVATE trigrasp::taxonomy)
  add_test(NAME cli_readme_example COMMAND cli_readme_example)
  set_tests_properties(cli_readme_example PROPERTIES TIMEOUT 300)
endif()

# Reliability (issue 9): hard limits, degenerate objects and determinism of `trigrasp plan`.
if(EXISTS ${TRIGRASP_SOURCE_ROOT}/cli/plan_command.cc)
  trigrasp_test(cli_plan_limits_reliability_test SOURCES plan_limits_reliability_test.cc
    DEPS nlohmann_json::nlohmann_json)
  add_dependencies(cli_plan_limits_reliability_test trigrasp)
endif()

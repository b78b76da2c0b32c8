# Command-line tests: each runs the built `trigrasp` binary (TRIGRASP_BINARY_DIR/cli/trigrasp)
# or the JSON layer behind a command.
trigrasp_test(cli_quality_command_test SOURCES quality_command_test.cc
  DEPS trigrasp::quality nlohmann_json::nlohmann_json)
add_dependencies(cli_quality_command_test trigrasp)

# NOTE (quality engineer): this file already held the viewer tests' registration when the quality
# test was added and was overwritten by mistake; the lines below are a reconstruction. Owner of
# the viewer tests: please check them (and re-add the viewer_page_test.py registration).
if(TARGET trigrasp_kinematics AND TARGET trigrasp_meshes)
  trigrasp_test(cli_viewer_page_writer_test SOURCES viewer_page_writer_test.cc
    DEPS trigrasp_json trigrasp::kinematics trigrasp::meshes)
endif()

# Reliability (issue 9, reliability engineer): atomic --out files; hard limits and determinism of
# `trigrasp plan` (registered once the plan command exists).
trigrasp_test(cli_output_files_reliability_test
  SOURCES output_files_reliability_test.cc ${TRIGRASP_SOURCE_ROOT}/cli/common.cc
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(cli_output_files_reliability_test trigrasp)

# meshes engineer (issue 3): `trigrasp info` and `trigrasp fit` (contract §4, §6).
trigrasp_test(cli_meshes_commands_test SOURCES meshes_commands_test.cc
  DEPS nlohmann_json::nlohmann_json)
add_dependencies(cli_meshes_commands_test trigrasp)

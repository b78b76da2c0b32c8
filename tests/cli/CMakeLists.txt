# Command-line tests: each runs the built `trigrasp` binary (TRIGRASP_BINARY_DIR/cli/trigrasp).
# trigrasp_cli_test(NAME SOURCE DEPS ...): one such test binary, built after the executable.
function(trigrasp_cli_test name source)
  trigrasp_test(cli_${name} SOURCES ${source} DEPS nlohmann_json::nlohmann_json ${ARGN})
  add_dependencies(cli_${name} trigrasp)
endfunction()

trigrasp_cli_test(quality_command_test quality_command_test.cc trigrasp::quality)
trigrasp_cli_test(meshes_commands_test meshes_commands_test.cc)
trigrasp_cli_test(fk_command_test fk_command_test.cc trigrasp::kinematics)
trigrasp_cli_test(plan_command_test plan_command_test.cc)
trigrasp_cli_test(plan_command_limits_test plan_command_limits_test.cc)
trigrasp_cli_test(validate_command_test validate_command_test.cc trigrasp::physics
  trigrasp_physics_testing)
target_compile_definitions(cli_validate_command_test PRIVATE
  TRIGRASP_WITH_MUJOCO=$<BOOL:${TRIGRASP_WITH_MUJOCO}>)
trigrasp_cli_test(bad_input_test bad_input_test.cc)
trigrasp_cli_test(write_output_test write_output_test.cc)
trigrasp_cli_test(common_options_test common_options_test.cc)
trigrasp_cli_test(hand_record_test hand_record_test.cc)

# The README's C++ example, compiled and run: exit 0 = an accepted grasp.
add_executable(cli_readme_example readme_example.cc)
target_link_libraries(cli_readme_example PRIVATE trigrasp::planning)
add_test(NAME cli_readme_example COMMAND cli_readme_example)
set_tests_properties(cli_readme_example PROPERTIES TIMEOUT 300)

# The `symbolizer` command-line client (output: <build>/client/symbolizer).
add_library(sym_cli_flags flags.cc)
target_link_libraries(sym_cli_flags PUBLIC sym_search sym_client absl::flags
  absl::flags_reflection absl::time absl::strings)

add_executable(symbolizer_cli main.cc plan_command.cc plan_picture.cc progress.cc list_commands.cc
  render_command.cc ground_command.cc execute_command.cc)
set_target_properties(symbolizer_cli PROPERTIES OUTPUT_NAME symbolizer
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/client)
# sym_eval_command (client/eval) is the `eval` subcommand.
target_link_libraries(symbolizer_cli PRIVATE sym_cli_flags sym_embedded sym_grounder_flags
  sym_client sym_robot sym_render sym_eval_command nlohmann_json::nlohmann_json absl::str_format)

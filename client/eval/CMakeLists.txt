# The evaluation harness (issue 7): ProDG scoring of external PDDL, planning suites over the
# worlds, the noise sweep, paper-shaped reports and PNG plots. In-process: no services needed.
if(NOT TARGET sym_planner OR NOT TARGET sym_worlds)
  return()
endif()

execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short HEAD
  OUTPUT_VARIABLE sym_eval_git OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT sym_eval_git)
  set(sym_eval_git unknown)
endif()

# The paper's figures, embedded (cmake/Embed.cmake), so an installed binary needs no data path.
symbolizer_embed_files(TARGET sym_eval_data NAMESPACE symbolizer::eval::data BASE_DIR data
                       FILES paper_tables.tsv)

add_library(sym_eval_harness
  metrics.cc replay.cc prodg_score.cc suites.cc runner.cc plot.cc report.cc
  grounding_eval.cc paper_tables.cc)
target_link_libraries(sym_eval_harness PUBLIC sym_eval_data sym_planner sym_worlds sym_pddl sym_search
  sym_grounders sym_eval sym_task nlohmann_json::nlohmann_json absl::strings absl::str_format
  sym_image opencv_core opencv_imgproc)
target_compile_definitions(sym_eval_harness PRIVATE
  SYMBOLIZER_VERSION="${PROJECT_VERSION}" SYMBOLIZER_GIT_COMMIT="${sym_eval_git}")
# The VLM baselines (and VLM grounding in `eval grounding`) need the VLM backend.
if(TARGET sym_vlm)
  target_sources(sym_eval_harness PRIVATE baselines.cc)
  target_link_libraries(sym_eval_harness PUBLIC sym_vlm)
  target_compile_definitions(sym_eval_harness PUBLIC SYMBOLIZER_HAVE_VLM=1)
endif()

# The `eval` command reuses the CLI's shared flags (client/cli/flags.h) and grounder flags.
if(TARGET sym_cli_flags AND TARGET sym_grounder_flags)
  # execution_eval drives sessions on the embedded services with the simulated robot.
  add_library(sym_eval_command eval_command.cc execution_eval.cc)
  target_link_libraries(sym_eval_command PUBLIC sym_eval_harness sym_cli_flags sym_grounder_flags
    sym_embedded sym_robot sym_client absl::flags absl::str_format)
  target_compile_definitions(sym_eval_command PRIVATE
    SYMBOLIZER_DEFAULT_DATA_DIR="${SYMBOLIZER_SHARED_DIR}/data")
  add_executable(symbolizer-eval eval_main.cc)
  set_target_properties(symbolizer-eval PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/client)
  target_link_libraries(symbolizer-eval PRIVATE sym_eval_command)
endif()


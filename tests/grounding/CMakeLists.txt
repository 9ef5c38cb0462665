# VLM grounding and grounding-evaluation tests. The wire tests run a real HTTP server on loopback.
if(NOT TARGET sym_vlm)
  return()
endif()
find_package(ZLIB REQUIRED)  # the wire tests write PNG chunks

symbolizer_test(NAME vlm_schema_test
  SRCS schema_test.cc reply_parser_test.cc image_test.cc
  DEPS sym_vlm sym_pddl sym_image sym_render opencv_core
  LABELS unit grounding)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/wire_test.cc AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/grounder_e2e_test.cc)
  symbolizer_test(NAME vlm_wire_test
    SRCS wire_test.cc grounder_e2e_test.cc
    DEPS sym_vlm sym_pddl sym_fake_vlm_server opencv_core ZLIB::ZLIB
    LABELS unit grounding)
endif()
symbolizer_test(NAME vlm_planning_test
  SRCS planning_test.cc
  DEPS sym_vlm sym_pddl sym_fake_vlm_server
  LABELS unit grounding)
if(TARGET sym_eval AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/eval_metrics_test.cc)
  symbolizer_test(NAME grounding_eval_test
    SRCS eval_metrics_test.cc
    DEPS sym_eval
    LABELS unit grounding)
endif()
set(ground_command_src ${PROJECT_SOURCE_DIR}/client/cli/ground_command.cc)
if(EXISTS ${ground_command_src} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ground_command_test.cc)
  # The command's logic, compiled without the CLI's flag machinery (no gRPC needed).
  symbolizer_test(NAME ground_command_test
    SRCS ground_command_test.cc ${ground_command_src}
    DEPS sym_vlm sym_pddl sym_fake_vlm_server
    LABELS unit grounding)
  target_compile_definitions(ground_command_test PRIVATE SYMBOLIZER_GROUND_COMMAND_LOGIC_ONLY=1)
  # The real binary as a subprocess, when this build has it.
  if(TARGET symbolizer_cli)
    symbolizer_test(NAME ground_cli_test
      SRCS ground_command_test.cc
      DEPS sym_vlm sym_pddl sym_fake_vlm_server
      LABELS unit grounding)
    target_compile_definitions(ground_cli_test PRIVATE
      SYMBOLIZER_CLI_PATH="$<TARGET_FILE:symbolizer_cli>")
    add_dependencies(ground_cli_test symbolizer_cli)
  endif()
endif()

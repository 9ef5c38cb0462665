# Renderers, sprite / ViPlan worlds and the conformance suite over every registered world.
symbolizer_test(NAME render_test SRCS render_test.cc
  DEPS sym_render sym_sprite_render LABELS unit)
if(TARGET sym_sprite_worlds AND TARGET sym_viplan_worlds)
  symbolizer_test(NAME sim_worlds_test SRCS worlds_test.cc
    DEPS sym_sprite_worlds sym_viplan_worlds nlohmann_json::nlohmann_json LABELS unit)
endif()
if(TARGET sym_worlds)
  # The render subcommand's logic, compiled without the CLI's flag glue.
  symbolizer_test(NAME render_command_test
    SRCS render_command_test.cc ${PROJECT_SOURCE_DIR}/client/cli/render_command.cc
    DEPS sym_worlds sym_render sym_sprite_worlds LABELS unit)
  target_compile_definitions(render_command_test PRIVATE SYMBOLIZER_RENDER_COMMAND_LOGIC_ONLY=1)
endif()
if(TARGET sym_worlds)
  symbolizer_test(NAME world_conformance_test SRCS world_conformance_test.cc
    DEPS sym_worlds sym_render LABELS conformance)
endif()
# The GIF encoder, decoded by an independent decoder (giflib), and plan strips.
find_package(GIF)
if(GIF_FOUND)
  symbolizer_test(NAME gif_test SRCS gif_test.cc DEPS sym_render GIF::GIF LABELS unit)
endif()
# The worlds through the `symbolizer` binary and the Reset RPC (scale, acceptance, household PDDL).
if(TARGET symbolizer_cli AND TARGET sym_embedded)
  symbolizer_test(NAME worlds_cli_test SRCS worlds_cli_test.cc
    DEPS sym_embedded sym_client nlohmann_json::nlohmann_json LABELS unit)
  add_dependencies(worlds_cli_test symbolizer_cli)
endif()

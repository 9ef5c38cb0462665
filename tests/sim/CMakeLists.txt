# Renderers, sprite / ViPlan worlds and the conformance suite over every registered world.
symbolizer_test(NAME render_test SRCS render_test.cc
  DEPS sym_render sym_sprite_render LABELS unit)
if(TARGET sym_sprite_worlds AND TARGET sym_viplan_worlds)
  symbolizer_test(NAME sim_worlds_test SRCS worlds_test.cc
    DEPS sym_sprite_worlds sym_viplan_worlds nlohmann_json::nlohmann_json LABELS unit)
endif()

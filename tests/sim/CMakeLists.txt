# Renderers, sprite / ViPlan worlds and the conformance suite over every registered world.
symbolizer_test(NAME render_test SRCS render_test.cc
  DEPS sym_render sym_sprite_render LABELS unit)

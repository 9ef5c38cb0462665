# PDDLGym-style sprite worlds: PDDL dynamics (sym_pddl_world) plus 2D renderers.
add_library(sym_sprite_render sprite_renderers.cc pddlgym_problems.cc pddlgym_domains.cc)
target_link_libraries(sym_sprite_render PUBLIC sym_render sym_task sym_sim_data)
if(TARGET sym_pddl_world)
  add_library(sym_sprite_worlds sprite_worlds.cc)
  target_link_libraries(sym_sprite_worlds PUBLIC sym_sprite_render sym_pddl_world sym_world)
endif()

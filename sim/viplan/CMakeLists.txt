# ViPlan-style worlds: ViPlan's Blocksworld (image) and Household (text) over sym_pddl_world.
add_library(sym_viplan_render viplan_render.cc viplan_data.cc)
target_link_libraries(sym_viplan_render PUBLIC sym_render sym_task sym_sim_data)
if(TARGET sym_pddl_world)
  add_library(sym_viplan_worlds viplan_worlds.cc household.cc)
  target_link_libraries(sym_viplan_worlds PUBLIC sym_viplan_render sym_pddl_world sym_world)
endif()

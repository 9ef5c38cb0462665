# The generic PDDL world (world "pddl").
add_library(sym_pddl_world pddl_world.cc scene_rules.cc)
target_link_libraries(sym_pddl_world PUBLIC sym_pddl sym_world sym_sim_data)

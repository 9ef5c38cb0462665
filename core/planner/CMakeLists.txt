# The planning pipeline: grounding, compilation in the simulator, search, validation.
if(TARGET sym_search AND TARGET sym_pddl)
  add_library(sym_planner planner.cc)
  target_link_libraries(sym_planner PUBLIC sym_grounding sym_search sym_pddl sym_task)
endif()

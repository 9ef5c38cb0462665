# Closed-loop execution: plan replay and validation, and the session that monitors and replans.
if(TARGET sym_planner)
  add_library(sym_execution replay.cc session.cc)
  target_link_libraries(sym_execution PUBLIC sym_planner sym_search sym_pddl sym_task)
endif()

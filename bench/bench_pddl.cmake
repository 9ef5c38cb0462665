# bench_pddl: successor generation speed and compile time of the generic PDDL world.
if(TARGET sym_pddl_world)
  add_executable(bench_pddl ${CMAKE_CURRENT_LIST_DIR}/bench_pddl.cc)
  target_link_libraries(bench_pddl PRIVATE sym_pddl_world)
endif()

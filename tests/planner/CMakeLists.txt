# The planning pipeline and its in-process parts: simulator, oracle grounder, planner.
if(TARGET sym_worlds)
  symbolizer_test(NAME simulator_test SRCS simulator_test.cc DEPS sym_worlds LABELS unit)
endif()
symbolizer_test(NAME oracle_grounder_test SRCS oracle_grounder_test.cc
  DEPS sym_grounders LABELS unit)
if(TARGET sym_planner AND TARGET sym_worlds)
  symbolizer_test(NAME planner_test SRCS planner_test.cc
    DEPS sym_planner sym_worlds LABELS integration)
endif()

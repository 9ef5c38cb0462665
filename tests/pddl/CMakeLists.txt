symbolizer_test(NAME pddl_test
  SRCS pddl_parser_test.cc pddl_data_test.cc pddl_world_test.cc pddl_robustness_test.cc pddl_io_test.cc
    pddl_hardening_test.cc
  DEPS sym_pddl_world sym_pddl Threads::Threads
  LABELS unit)

# Search engine tests: explicit fixtures (always) and PDDLGym problems through the PDDL world
# (once that world is in the build).
symbolizer_test(NAME search_engines_test SRCS engines_test.cc DEPS sym_search LABELS search)
symbolizer_test(NAME search_structures_test SRCS structures_test.cc DEPS sym_search LABELS search)
symbolizer_test(NAME search_evaluators_test SRCS evaluators_test.cc DEPS sym_search LABELS search)
symbolizer_test(NAME search_custom_heuristic_test SRCS custom_heuristic_test.cc DEPS sym_search
  LABELS search)
if(TARGET sym_pddl_world AND TARGET sym_generators)
  symbolizer_test(NAME search_pddl_test SRCS pddl_search_test.cc DEPS sym_search sym_pddl_world
    LABELS search)
  symbolizer_test(NAME search_generators_test SRCS generators_test.cc
    DEPS sym_search sym_generators sym_pddl_world LABELS search)
  symbolizer_test(NAME search_anytime_test SRCS anytime_test.cc
    DEPS sym_search sym_generators sym_pddl_world LABELS search)
  # Every engine against the runs recorded in tests/data/search_golden.tsv.
  symbolizer_test(NAME search_golden_test SRCS golden_test.cc
    DEPS sym_search sym_generators sym_pddl_world LABELS search)
endif()
# The same searches through a real simulator service on loopback (needs the gRPC build).
if(TARGET sym_embedded AND TARGET sym_generators)
  symbolizer_test(NAME search_remote_test SRCS remote_search_test.cc
    DEPS sym_search sym_embedded sym_client sym_generators LABELS search integration)
endif()

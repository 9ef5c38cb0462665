# Search engine tests: explicit fixtures (always) and PDDLGym problems through the PDDL world
# (once that world is in the build).
symbolizer_test(NAME search_engines_test SRCS engines_test.cc DEPS sym_search LABELS search)
symbolizer_test(NAME search_structures_test SRCS structures_test.cc DEPS sym_search LABELS search)

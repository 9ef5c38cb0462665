# Search engines over the SuccessorGenerator interface (no action model, no transport).
add_library(sym_search
  search.cc engine.cc best_first.cc evaluators.cc novelty_evaluators.cc heuristics.cc
  engines_best_first.cc engines_width.cc engine_custom_heuristic.cc engine_anytime.cc novelty.cc
  state_registry.cc)
target_link_libraries(sym_search PUBLIC sym_task sym_registry absl::flat_hash_set absl::status
  absl::statusor absl::strings absl::time absl::span)

# The Grounder interface and the offline oracle backend; the VLM backend lives in vlm/, and the
# backends by name (sym_grounders) sit above both.
add_library(sym_grounding grounder.cc oracle_grounder.cc)
target_link_libraries(sym_grounding PUBLIC sym_task absl::flat_hash_set absl::flat_hash_map
  absl::strings absl::synchronization)
add_subdirectory(vlm)
add_library(sym_grounders grounder_factory.cc)
target_link_libraries(sym_grounders PUBLIC sym_grounding sym_vlm sym_registry)

# PDDL parser, grounder, validator, writer and JSON state conversion.
add_library(sym_pddl sexpr.cc parser.cc grounded_task.cc mutex_groups.cc validate.cc writer.cc state_json.cc)
target_link_libraries(sym_pddl PUBLIC sym_task absl::flat_hash_map absl::flat_hash_set absl::inlined_vector absl::strings
                      nlohmann_json::nlohmann_json)

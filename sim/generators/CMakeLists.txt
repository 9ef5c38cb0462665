# Seeded instance generators (PDDL problem text) for tests and benchmarks.
add_library(sym_generators instance_generators.cc)
target_link_libraries(sym_generators PUBLIC sym_task absl::statusor absl::strings)

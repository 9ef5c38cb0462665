# Value types shared by every layer, and the successor interface over them.
add_library(sym_task atom.cc vocabulary.cc task.cc)
target_link_libraries(sym_task PUBLIC sym_util absl::flat_hash_map absl::hash absl::span absl::strings)

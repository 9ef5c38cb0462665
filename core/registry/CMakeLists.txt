# The component registry and its typed options (see registry.h).
add_library(sym_registry options.cc)
target_link_libraries(sym_registry PUBLIC sym_util absl::flat_hash_map PRIVATE nlohmann_json::nlohmann_json)

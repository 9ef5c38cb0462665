add_library(sym_world world_registry.cc)
target_link_libraries(sym_world PUBLIC sym_task sym_registry)

# Bullet physics worlds (bullet-blocks, bullet-hanoi) and the physics core the kitchen shares.
if(NOT TARGET PkgConfig::BULLET)
  return()
endif()
add_library(sym_bullet_core physics.cc)
target_link_libraries(sym_bullet_core PUBLIC absl::status absl::statusor absl::strings absl::span
                      absl::synchronization PRIVATE PkgConfig::BULLET)
# Same bytes on every run of a build: no fused multiply-add contraction (SIM.md §4.9).
target_compile_options(sym_bullet_core PRIVATE -ffp-contract=off)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/blocks_world.cc)
  add_library(sym_bullet_worlds physics_task.cc blocks_world.cc hanoi_world.cc bullet_worlds.cc)
  target_link_libraries(sym_bullet_worlds PUBLIC sym_bullet_core sym_render3d sym_render sym_world sym_pddl_world
                        PkgConfig::BULLET nlohmann_json::nlohmann_json)
  target_compile_options(sym_bullet_worlds PRIVATE -ffp-contract=off)
endif()

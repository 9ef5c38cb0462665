# The physics-backed kitchen world; shares the Bullet worlds' physics task frame.
if(NOT TARGET sym_bullet_worlds)
  return()
endif()
add_library(sym_kitchen_world kitchen_world.cc)
target_link_libraries(sym_kitchen_world PUBLIC sym_bullet_worlds PkgConfig::BULLET)
target_compile_options(sym_kitchen_world PRIVATE -ffp-contract=off)

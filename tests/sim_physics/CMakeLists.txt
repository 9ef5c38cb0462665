# Physics worlds, the 3D renderer and the kitchen.
if(TARGET sym_render3d)
  symbolizer_test(NAME render3d_test SRCS render3d_test.cc DEPS sym_render3d sym_image opencv_core LABELS unit physics)
endif()
if(TARGET sym_bullet_core)
  symbolizer_test(NAME bullet_physics_test SRCS physics_test.cc DEPS sym_bullet_core PkgConfig::BULLET
                  LABELS unit physics)
endif()
if(TARGET sym_bullet_worlds)
  symbolizer_test(NAME bullet_worlds_test SRCS bullet_worlds_test.cc
                  DEPS sym_bullet_worlds sym_image opencv_core LABELS unit physics)
endif()
if(TARGET sym_kitchen_world)
  symbolizer_test(NAME kitchen_world_test SRCS kitchen_world_test.cc
                  DEPS sym_kitchen_world sym_image opencv_core LABELS unit physics)
endif()

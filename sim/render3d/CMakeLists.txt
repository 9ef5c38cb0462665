# Headless software rasterizer for the 3D physics worlds; core/image encodes PNG / JPEG.
add_library(sym_render3d render3d.cc)
target_link_libraries(sym_render3d PUBLIC absl::status absl::statusor absl::strings absl::span
                      PRIVATE sym_image opencv_core opencv_imgproc)
target_include_directories(sym_render3d SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Same pixels on every run of a build: no fused multiply-add contraction.
target_compile_options(sym_render3d PRIVATE -ffp-contract=off)

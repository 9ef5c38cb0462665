# 2D drawing helpers on OpenCV images, animated GIF writing (giflib) and frame
# strips, shared by every renderer and the CLI's plan pictures.
add_library(sym_render canvas.cc colors.cc gif.cc strip.cc)
find_package(GIF REQUIRED)
target_link_libraries(sym_render PUBLIC sym_util sym_image absl::span absl::strings opencv_core opencv_imgproc
                      PRIVATE GIF::GIF)
target_include_directories(sym_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# 2D drawing helpers on OpenCV images, image encoding (PNG / JPEG, animated GIF via giflib) and frame
# strips, shared by every renderer and the CLI's plan pictures.
add_library(sym_render image.cc canvas.cc colors.cc gif.cc strip.cc)
find_package(ZLIB REQUIRED)
find_package(GIF REQUIRED)
target_link_libraries(sym_render PUBLIC sym_util absl::span absl::strings ${OpenCV_LIBS}
                      PRIVATE ZLIB::ZLIB GIF::GIF)
target_include_directories(sym_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# 2D drawing helpers on OpenCV images and image encoding (PNG / JPEG), shared by every renderer.
add_library(sym_render image.cc canvas.cc colors.cc)
find_package(ZLIB REQUIRED)
target_link_libraries(sym_render PUBLIC sym_util absl::span absl::strings ${OpenCV_LIBS} PRIVATE ZLIB::ZLIB)
target_include_directories(sym_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

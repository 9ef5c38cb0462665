# Image files in memory (PNG, JPEG, WebP, GIF) on the codec libraries themselves, below every
# renderer and the VLM image preparation.
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(GIF REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)
add_library(sym_image image_codec.cc)
target_link_libraries(sym_image PUBLIC sym_util opencv_core
                      PRIVATE PNG::PNG JPEG::JPEG GIF::GIF ZLIB::ZLIB PkgConfig::WEBP)
target_include_directories(sym_image SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# core/image: the codecs, checked against the libraries' own encoders.
find_package(JPEG REQUIRED)
find_package(GIF REQUIRED)
find_package(ZLIB REQUIRED)
pkg_check_modules(WEBP_ENCODER REQUIRED IMPORTED_TARGET libwebp)
symbolizer_test(NAME image_codec_test SRCS image_codec_test.cc
  DEPS sym_image JPEG::JPEG GIF::GIF ZLIB::ZLIB PkgConfig::WEBP_ENCODER
  LABELS unit)

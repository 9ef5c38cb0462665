// Bounds on the images the codecs accept, without the codecs' headers (OpenCV).
#ifndef SYMBOLIZER_CORE_IMAGE_IMAGE_LIMITS_H_
#define SYMBOLIZER_CORE_IMAGE_IMAGE_LIMITS_H_

#include <cstdint>

namespace symbolizer::image {

// The most pixels a decode accepts by default: 8192 x 8192, far beyond any camera frame.
inline constexpr int64_t kMaxImagePixels = int64_t{8192} * 8192;

}  // namespace symbolizer::image

#endif  // SYMBOLIZER_CORE_IMAGE_IMAGE_LIMITS_H_

// Image preparation for VLM prompts: decode (which also validates), shrink to a maximum side and
// re-encode (core/image) when needed, labelled with the MIME type of the bytes actually sent (the
// reference labelled JPEG frames as PNG; REFERENCE.md §1.4).
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_IMAGE_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_IMAGE_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/image/image_limits.h"

namespace symbolizer::vlm {

struct PreparedImage {
  std::string bytes;
  std::string mime_type;  // "image/jpeg" or "image/png"
  int width = 0;
  int height = 0;
};

// Decodes `bytes` (PNG, JPEG, WebP or GIF; which validates them), downscales (area interpolation)
// so that neither side exceeds `max_side` (0: keep the size), and re-encodes: JPEG stays JPEG
// (quality 90), everything else becomes PNG. A JPEG or PNG that needs no resizing is passed through
// unchanged (no second lossy generation). INVALID_ARGUMENT when the bytes are not a decodable
// image or declare more than `max_pixels`.
absl::StatusOr<PreparedImage> PrepareImage(absl::string_view bytes, int max_side,
                                           int64_t max_pixels = image::kMaxImagePixels);

}  // namespace symbolizer::vlm

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_IMAGE_H_

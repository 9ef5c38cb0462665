// Image decoding: the codecs (PNG, JPEG, WebP, GIF), then decode, downscale and re-encode (what
// the grounder does to every observation image before it goes to a VLM).
#include <cstddef>
#include <cstdint>

#include "core/grounding/vlm/image.h"
#include "core/image/image_codec.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace symbolizer;
  const absl::string_view bytes = fuzz::Bytes(data, size);
  (void)image::DecodeImage(bytes);
  (void)vlm::PrepareImage(bytes, 64);
  return 0;
}

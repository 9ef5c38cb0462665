// Image decoding: MIME sniffing, then decode, downscale and re-encode (what the
// grounder does to every observation image before it goes to a VLM).
#include <cstddef>
#include <cstdint>

#include "core/grounding/vlm/image.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  using namespace symbolizer;
  const absl::string_view bytes = fuzz::Bytes(data, size);
  (void)vlm::SniffImageMime(bytes);
  (void)vlm::PrepareImage(bytes, 64);
  return 0;
}

// JSON state decoding (grounding replies, fixtures, the CLI) against the blocks
// vocabulary.
#include <cstddef>
#include <cstdint>

#include "core/pddl/state_json.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace symbolizer;
  absl::StatusOr<pddl::NamedState> state =
      pddl::StateFromJsonText(fuzz::Bytes(data, size), fuzz::Blocks());
  if (state.ok()) (void)pddl::StateToJsonText(*state);
  return 0;
}

// The VLM reply path in both wire formats: the HTTP body as an OpenAI-style
// (chat completions) or a Gemini (generateContent) response, chosen by the
// first byte, then the structured answer it carries parsed as objects, atoms or
// goal literals.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/grounding/vlm/provider.h"
#include "core/grounding/vlm/reply_parser.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace symbolizer;
  if (size == 0) return 0;
  static const vlm::Provider* providers[2] = {
      vlm::MakeProvider(vlm::ProviderSettings{"openai", "http://127.0.0.1:1/v1", "m", "k"})
          ->release(),
      vlm::MakeProvider(vlm::ProviderSettings{"gemini", "http://127.0.0.1:1", "m", "k"})
          ->release()};
  vlm::HttpResponse response;
  response.status = (data[0] & 0x80) ? 429 : 200;
  response.headers = {{"retry-after", "1"}};
  response.body = std::string(fuzz::Bytes(data + 1, size - 1));
  const vlm::CallOutcome outcome = providers[data[0] & 1]->Interpret(response);
  // The reply itself (also when the body was not an envelope, so both layers
  // get coverage).
  const std::string& text = outcome.status.ok() ? outcome.text : response.body;
  (void)vlm::ParseObjectsReply(text, fuzz::Blocks());
  (void)vlm::ParseAtomsReply(text, fuzz::Blocks(), fuzz::BlockObjects(), (data[0] & 2) != 0);
  return 0;
}

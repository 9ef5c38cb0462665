// The VLM grounding backend: stage 1 (objects), stage 2 (atoms), goal literals and successor
// prediction, each one structured-output completion (or several when the schema must be split)
// with a domain-agnostic system prompt and k in-context examples as real multi-turn turns.
// Every reply is re-checked against the vocabulary (reply_parser.h).
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_VLM_GROUNDER_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_VLM_GROUNDER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"
#include "core/grounding/vlm/http_transport.h"
#include "core/grounding/vlm/vlm_client.h"

namespace symbolizer {

// Settings that have no place in VlmConfig (which is filled from flags and configs).
struct VlmGrounderOptions {
  std::unique_ptr<vlm::HttpTransport> transport;  // null: libcurl
  absl::Duration retry_base_delay = absl::Milliseconds(500);
  absl::Duration retry_max_delay = absl::Seconds(30);
  int max_image_side = 768;     // longer image sides are scaled down to this
  std::string exclude_problem;  // example problem stem never to use (the query's own)
};

// INVALID_ARGUMENT for bad settings (provider, URL, model, cache mode), FAILED_PRECONDITION for
// a missing API key, NOT_FOUND / INVALID_ARGUMENT for an unreadable examples folder.
absl::StatusOr<std::unique_ptr<Grounder>> MakeVlmGrounder(const VlmConfig& config);
absl::StatusOr<std::unique_ptr<Grounder>> MakeVlmGrounder(const VlmConfig& config,
                                                          VlmGrounderOptions options);

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_VLM_GROUNDER_H_

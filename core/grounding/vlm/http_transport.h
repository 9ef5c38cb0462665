// A minimal HTTP POST interface for the VLM providers, and its libcurl implementation. Kept
// behind an interface so the provider code never touches curl and the retry / cache layers can
// be exercised with any transport. This file's .cc is the only code that links libcurl.
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_HTTP_TRANSPORT_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_HTTP_TRANSPORT_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"

namespace symbolizer::vlm {

struct HttpRequest {
  std::string url;
  // Header names as sent; values may hold secrets (API keys) and are never logged or cached.
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
};

struct HttpResponse {
  int status = 0;
  std::vector<std::pair<std::string, std::string>> headers;  // names lower-cased
  std::string body;

  // The first header named `name` (case-insensitive), or empty.
  std::string Header(absl::string_view name) const;
};

class HttpTransport {
 public:
  virtual ~HttpTransport() = default;
  // POSTs `request`. An HTTP error status is a successful call (the caller maps it); the Status
  // is an error only when no response arrived: UNAVAILABLE for connection failures,
  // DEADLINE_EXCEEDED when `timeout` passed, INVALID_ARGUMENT for a malformed URL.
  virtual absl::StatusOr<HttpResponse> Post(const HttpRequest& request, absl::Duration timeout) = 0;
};

// libcurl-backed transport. Thread-safe: every call uses its own easy handle.
std::unique_ptr<HttpTransport> MakeCurlTransport();

}  // namespace symbolizer::vlm

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_HTTP_TRANSPORT_H_

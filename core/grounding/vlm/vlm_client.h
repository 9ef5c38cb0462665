// One structured-output completion with everything around the wire: reply cache (record /
// replay), retries with exponential backoff and full jitter on retryable failures (429 rate
// limits, 5xx, connection errors, timeouts) honouring the server's Retry-After, no retry of quota
// errors, the Gemini responseJsonSchema -> responseSchema fallback, and the caller's deadline
// respected end to end (no attempt or sleep past it).
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_VLM_CLIENT_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_VLM_CLIENT_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"
#include "core/grounding/vlm/http_transport.h"
#include "core/grounding/vlm/provider.h"
#include "core/grounding/vlm/reply_cache.h"
#include "core/util/deadline.h"

namespace symbolizer::vlm {

struct RetryPolicy {
  int max_retries = 4;  // retries after the first attempt
  absl::Duration base_delay = absl::Milliseconds(500);
  absl::Duration max_delay = absl::Seconds(30);
  // A server asking for a longer wait than this (e.g. a per-day quota) is not retried.
  absl::Duration max_retry_after = absl::Seconds(60);
};

struct Completion {
  std::string text;
  GroundingUsage usage;
};

class VlmClient {
 public:
  // `cache` may be null (mode off). `seed` seeds the jitter.
  VlmClient(std::unique_ptr<Provider> provider, std::unique_ptr<HttpTransport> transport,
            std::unique_ptr<ReplyCache> cache, RetryPolicy retry, absl::Duration call_timeout,
            uint64_t seed);

  const Provider& provider() const { return *provider_; }
  // The schema dialect to build prompts in, and the fallback (if any) to build as well.
  Dialect dialect() const { return provider_->dialect(); }

  absl::StatusOr<Completion> Complete(const Prompt& prompt, const Deadline& deadline);

  // HTTP requests sent so far, retries and failed calls included (a failed Complete reports no
  // usage, so callers that must count every call read this before and after).
  int64_t http_requests() const { return http_requests_.load(); }

 private:
  absl::Duration Backoff(int retry);

  std::unique_ptr<Provider> provider_;
  std::unique_ptr<HttpTransport> transport_;
  std::unique_ptr<ReplyCache> cache_;
  RetryPolicy retry_;
  absl::Duration call_timeout_;
  std::atomic<bool> use_fallback_{false};
  std::atomic<int64_t> http_requests_{0};  // set once the primary schema field was rejected
  std::mutex rng_mu_;
  std::mt19937_64 rng_;
};

// Settings of a client that have no place in VlmConfig (which is filled from flags and configs).
struct VlmClientOptions {
  std::unique_ptr<HttpTransport> transport;  // null: libcurl
  absl::Duration retry_base_delay = absl::Milliseconds(500);
  absl::Duration retry_max_delay = absl::Seconds(30);
};

// A client for `config`'s provider, model, cache, retries and timeout: INVALID_ARGUMENT for bad
// settings (provider, URL, model, timeout, token or retry limits, cache mode without a folder),
// FAILED_PRECONDITION for a missing API key (none is needed to replay), NOT_FOUND for a replay
// cache folder that does not exist. Used by the grounder and the planning baselines alike.
absl::StatusOr<std::unique_ptr<VlmClient>> MakeVlmClient(const VlmConfig& config,
                                                         VlmClientOptions options = {});

}  // namespace symbolizer::vlm

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_VLM_CLIENT_H_

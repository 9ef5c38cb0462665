#include "core/grounding/vlm/vlm_client.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "core/util/status_macros.h"

namespace symbolizer::vlm {
namespace {

absl::Status Annotate(const absl::Status& status, absl::string_view note) {
  return absl::Status(status.code(), absl::StrCat(status.message(), "; ", note));
}

}  // namespace

VlmClient::VlmClient(std::unique_ptr<Provider> provider, std::unique_ptr<HttpTransport> transport,
                     std::unique_ptr<ReplyCache> cache, RetryPolicy retry,
                     absl::Duration call_timeout, uint64_t seed)
    : provider_(std::move(provider)),
      transport_(std::move(transport)),
      cache_(std::move(cache)),
      retry_(retry),
      call_timeout_(call_timeout),
      rng_(seed) {}

absl::Duration VlmClient::Backoff(int retry) {
  absl::Duration ceiling = retry_.base_delay;
  for (int i = 0; i < retry && ceiling < retry_.max_delay; ++i) ceiling *= 2;
  ceiling = std::min(ceiling, retry_.max_delay);
  std::lock_guard<std::mutex> lock(rng_mu_);
  // Full jitter: uniform in [0, ceiling].
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  return ceiling * unit(rng_);
}

absl::StatusOr<Completion> VlmClient::Complete(const Prompt& prompt, const Deadline& deadline) {
  Completion result;
  bool can_fall_back =
      provider_->fallback_dialect().has_value() && !prompt.fallback_schema.is_null();
  bool fallback = can_fall_back && use_fallback_.load();
  HttpRequest request = provider_->BuildRequest(prompt, fallback);

  std::string key;
  if (cache_ != nullptr && cache_->mode() != CacheMode::kOff) {
    key = ReplyCache::Key(request.url, request.body);
    SYM_ASSIGN_OR_RETURN(std::optional<std::string> hit, cache_->Lookup(key));
    if (hit.has_value()) {
      HttpResponse cached;
      cached.status = 200;
      cached.body = *std::move(hit);
      CallOutcome outcome = provider_->Interpret(cached);
      if (outcome.status.ok()) {
        result.text = std::move(outcome.text);
        result.usage.cache_hits = 1;
        return result;
      }
      if (cache_->mode() == CacheMode::kReplay) return Annotate(outcome.status, "cached reply");
    } else if (cache_->mode() == CacheMode::kReplay) {
      return absl::NotFoundError(absl::StrCat("replay mode: no cached reply for this request (key ",
                                              key, " in ", cache_->dir(), ")"));
    }
  }

  absl::Status last;
  for (int attempt = 0;; ++attempt) {
    if (deadline.Expired()) {
      return last.ok() ? absl::DeadlineExceededError("deadline passed before the VLM call")
                       : Annotate(last, "deadline passed before a retry");
    }
    const absl::Duration remaining = deadline.Remaining();
    // Whether the caller's deadline, not the per-call timeout, bounds this attempt.
    const bool bounded_by_deadline = remaining < call_timeout_;
    absl::StatusOr<HttpResponse> response =
        transport_->Post(request, std::min(call_timeout_, remaining));
    ++result.usage.vlm_calls;
    ++http_requests_;
    CallOutcome outcome;
    if (!response.ok()) {
      outcome.status = response.status();
      // The transport may time out a hair before the deadline does (millisecond timers), so
      // an attempt the deadline bounded is never retried on its timeout.
      if (absl::IsDeadlineExceeded(outcome.status) && (bounded_by_deadline || deadline.Expired())) {
        return Annotate(outcome.status, "the caller's deadline passed");
      }
      // Connection failures and a per-call timeout inside the deadline are transient.
      outcome.retryable =
          absl::IsUnavailable(outcome.status) || absl::IsDeadlineExceeded(outcome.status);
    } else {
      outcome = provider_->Interpret(*response);
    }
    if (outcome.status.ok()) {
      result.text = std::move(outcome.text);
      result.usage.prompt_tokens += outcome.prompt_tokens;
      result.usage.completion_tokens += outcome.completion_tokens;
      if (cache_ != nullptr && cache_->mode() == CacheMode::kRecord) {
        SYM_RETURN_IF_ERROR(cache_->Store(key, request.url, response->body));
      }
      return result;
    }
    if (outcome.schema_rejected && can_fall_back && !fallback) {
      // Once per client: every later call goes straight to the fallback dialect.
      fallback = true;
      use_fallback_.store(true);
      request = provider_->BuildRequest(prompt, true);
      if (!key.empty()) key = ReplyCache::Key(request.url, request.body);
      --attempt;
      continue;
    }
    last = outcome.status;
    if (!outcome.retryable) return last;
    if (attempt >= retry_.max_retries) {
      return Annotate(last, absl::StrCat("gave up after ", attempt + 1, " attempts"));
    }
    absl::Duration wait = outcome.retry_after.has_value() ? *outcome.retry_after : Backoff(attempt);
    if (wait > retry_.max_retry_after) {
      return Annotate(
          last, absl::StrCat("server asks to wait ", absl::FormatDuration(wait), "; not retried"));
    }
    if (wait >= deadline.Remaining()) {
      return Annotate(last, absl::StrCat("not retried: waiting ", absl::FormatDuration(wait),
                                         " would pass the deadline"));
    }
    absl::SleepFor(wait);
  }
}

absl::StatusOr<std::unique_ptr<VlmClient>> MakeVlmClient(const VlmConfig& config,
                                                         VlmClientOptions options) {
  SYM_ASSIGN_OR_RETURN(std::string provider_name, ResolveProviderName(config));
  SYM_ASSIGN_OR_RETURN(CacheMode cache_mode, ParseCacheMode(config.cache_mode));
  if (config.base_url.empty()) {
    return absl::InvalidArgumentError("VLM base URL is empty (openai: the root ending in /v1)");
  }
  if (config.model.empty()) return absl::InvalidArgumentError("VLM model name is empty");
  if (config.timeout_seconds <= 0) {
    return absl::InvalidArgumentError("VLM timeout must be positive");
  }
  if (config.max_tokens <= 0) return absl::InvalidArgumentError("VLM max tokens must be positive");
  if (config.max_retries < 0) return absl::InvalidArgumentError("VLM max retries is negative");
  std::unique_ptr<ReplyCache> cache;
  if (cache_mode != CacheMode::kOff) {
    if (config.cache_dir.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("cache mode ", config.cache_mode, " needs a cache directory"));
    }
    SYM_ASSIGN_OR_RETURN(cache, ReplyCache::Open(config.cache_dir, cache_mode));
  }
  // Replaying needs no key: the request never leaves the process.
  std::string key;
  if (cache_mode != CacheMode::kReplay) {
    SYM_ASSIGN_OR_RETURN(key, ResolveApiKey(config));
  }
  ProviderSettings settings{provider_name,      config.base_url, config.model,     key,
                            config.temperature, config.seed,     config.max_tokens};
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<Provider> provider, MakeProvider(settings));
  std::unique_ptr<HttpTransport> transport = std::move(options.transport);
  if (transport == nullptr) transport = MakeCurlTransport();
  RetryPolicy retry;
  retry.max_retries = config.max_retries;
  retry.base_delay = options.retry_base_delay;
  retry.max_delay = options.retry_max_delay;
  return std::make_unique<VlmClient>(std::move(provider), std::move(transport), std::move(cache),
                                     retry, absl::Seconds(config.timeout_seconds),
                                     static_cast<uint64_t>(config.seed));
}

}  // namespace symbolizer::vlm

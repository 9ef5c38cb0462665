// Provider wire formats: turning a provider-neutral multi-turn prompt into an HTTP request for
// OpenAI Chat Completions (and the OpenAI-compatible servers: vLLM, llama.cpp, Ollama, Mistral)
// or Gemini generateContent, and turning the HTTP response back into reply text or a classified
// error (canonical code, retryable or not, server-requested delay). See docs/grounding.md for the
// error mapping and VLM_APIS.md for the formats.
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_PROVIDER_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_PROVIDER_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "core/grounding/grounder_config.h"
#include "core/grounding/vlm/http_transport.h"
#include "core/grounding/vlm/schema.h"
#include "core/registry/registry.h"

namespace symbolizer::vlm {

// One piece of a message: text, or an encoded image with its MIME type.
struct Part {
  std::string text;
  std::string image;
  std::string mime_type;
  std::string image_base64;  // optional precomputed base64 of `image` (examples: once at load)
};

inline Part TextPart(std::string text) {
  Part p;
  p.text = std::move(text);
  return p;
}
inline Part ImagePart(std::string bytes, std::string mime_type, std::string base64 = "") {
  Part p;
  p.image = std::move(bytes);
  p.mime_type = std::move(mime_type);
  p.image_base64 = std::move(base64);
  return p;
}

struct Message {
  bool assistant = false;  // false: user turn
  std::vector<Part> parts;
};

// A provider-neutral request: system prompt, example turns and the query, and the schema the
// answer must follow (in the provider's primary dialect, and its fallback where it has one).
struct Prompt {
  std::string system;
  std::vector<Message> messages;
  std::string schema_name;  // [A-Za-z0-9_-], at most 64 characters (OpenAI's rule)
  json schema;
  json fallback_schema;  // null unless the provider has a fallback dialect
};

// What one HTTP exchange amounted to.
struct CallOutcome {
  absl::Status status;  // OK: `text` holds the structured answer
  std::string text;
  int64_t prompt_tokens = 0;
  int64_t completion_tokens = 0;
  bool retryable = false;
  std::optional<absl::Duration> retry_after;  // what the server asked for, if anything
  bool schema_rejected = false;               // the primary schema field was not accepted
};

class Provider {
 public:
  virtual ~Provider() = default;
  virtual absl::string_view name() const = 0;
  virtual Dialect dialect() const = 0;
  // The dialect to retry in when the server rejects the primary one (Gemini: responseSchema).
  virtual std::optional<Dialect> fallback_dialect() const { return std::nullopt; }
  // `use_fallback` selects Prompt::fallback_schema and the matching request field.
  virtual HttpRequest BuildRequest(const Prompt& prompt, bool use_fallback) const = 0;
  virtual CallOutcome Interpret(const HttpResponse& response) const = 0;
};

// Resolved settings of a provider; `api_key` may be empty for local servers.
struct ProviderSettings {
  std::string provider;  // a name in ProviderRegistry()
  std::string base_url;
  std::string model;
  std::string api_key;
  double temperature = 0;  // negative: not sent (the provider's default)
  int64_t seed = 0;
  int max_tokens = 4096;
};

// One wire format. A new provider is one entry in provider.cc's registration list.
struct ProviderEntry : Component<Provider, const ProviderSettings&> {
  std::string api_key_env;  // the variable the key is read from by default
  std::string hosted_host;  // the provider's own endpoint, which needs a key; "" for servers
                            // users run themselves (vLLM, llama.cpp, Ollama)
};
const RegistryOf<ProviderEntry>& ProviderRegistry();

// The provider named by settings.provider. INVALID_ARGUMENT for an unknown name, an empty base
// URL or model.
absl::StatusOr<std::unique_ptr<Provider>> MakeProvider(const ProviderSettings& settings);

// The API key for `config`: api_key_file if set, else the env var api_key_env, else the
// provider's own variable (ProviderEntry::api_key_env). A hosted provider's own endpoint needs
// one: FAILED_PRECONDITION naming where it was looked for (never the key itself). Local servers
// may have none.
absl::StatusOr<std::string> ResolveApiKey(const VlmConfig& config);
// `config.provider`, lower-cased and validated; "openai" against a base URL on api.mistral.ai
// is "mistral" (its seed field and image form differ).
absl::StatusOr<std::string> ResolveProviderName(const VlmConfig& config);

// Shared HTTP error classification: canonical code, retryability and Retry-After.
CallOutcome ClassifyHttpError(absl::string_view provider, const HttpResponse& response);
// Retry-After / retry-after-ms headers, or Gemini's RetryInfo.retryDelay in the body.
std::optional<absl::Duration> ParseRetryAfter(const HttpResponse& response, absl::Time now);

}  // namespace symbolizer::vlm

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_PROVIDER_H_

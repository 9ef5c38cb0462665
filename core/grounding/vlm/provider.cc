#include "core/grounding/vlm/provider.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace symbolizer::vlm {
namespace {

const json* Get(const json& j, absl::string_view key) {
  if (!j.is_object()) return nullptr;
  auto it = j.find(std::string(key));
  return it == j.end() ? nullptr : &*it;
}

std::string GetString(const json& j, absl::string_view key) {
  const json* v = Get(j, key);
  return v != nullptr && v->is_string() ? v->get<std::string>() : "";
}

int64_t GetInt(const json& j, absl::string_view key) {
  const json* v = Get(j, key);
  return v != nullptr && v->is_number_integer() ? v->get<int64_t>() : 0;
}

std::string Trimmed(absl::string_view text, size_t max = 300) {
  std::string s(absl::StripAsciiWhitespace(text));
  if (s.size() > max) s = absl::StrCat(s.substr(0, max), "...");
  return s;
}

std::string JoinUrl(absl::string_view base, absl::string_view path) {
  while (absl::ConsumeSuffix(&base, "/")) {
  }
  return absl::StrCat(base, path);
}

std::string Base64Of(const Part& p) {
  return p.image_base64.empty() ? absl::Base64Escape(p.image) : p.image_base64;
}

CallOutcome Fail(absl::Status status) {
  CallOutcome out;
  out.status = std::move(status);
  return out;
}

// OpenAI's quota 429s (credits / spend limits) are not rate limits and are never retried.
bool IsOpenAiQuota(const json& error) {
  for (const char* field : {"code", "type"}) {
    std::string v = GetString(error, field);
    if (v == "insufficient_quota" || v == "credit_balance_exhausted" ||
        absl::EndsWith(v, "_spend_limit_exceeded") || v == "organization_usage_limit_exceeded") {
      return true;
    }
  }
  return absl::StrContains(GetString(error, "message"), "exceeded your current quota");
}

// Gemini: a QuotaFailure whose quotaId is a per-day quota resets only at midnight Pacific.
bool IsGeminiDailyQuota(const json& error) {
  const json* details = Get(error, "details");
  if (details == nullptr || !details->is_array()) return false;
  for (const json& d : *details) {
    const json* violations = Get(d, "violations");
    if (violations == nullptr || !violations->is_array()) continue;
    for (const json& v : *violations) {
      if (absl::StrContains(GetString(v, "quotaId"), "PerDay")) return true;
    }
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// OpenAI Chat Completions and compatible servers.

class OpenAiProvider : public Provider {
 public:
  OpenAiProvider(ProviderSettings settings, Dialect dialect)
      : settings_(std::move(settings)), dialect_(dialect) {}

  absl::string_view name() const override { return settings_.provider; }
  Dialect dialect() const override { return dialect_; }

  HttpRequest BuildRequest(const Prompt& prompt, bool /*use_fallback*/) const override {
    json messages = json::array();
    if (!prompt.system.empty()) {
      messages.push_back({{"role", "system"}, {"content", prompt.system}});
    }
    for (const Message& m : prompt.messages) {
      if (m.assistant) {
        std::string text;
        for (const Part& p : m.parts) text += p.text;
        messages.push_back({{"role", "assistant"}, {"content", text}});
        continue;
      }
      json content = json::array();
      for (const Part& p : m.parts) {
        if (!p.image.empty()) {
          std::string url = absl::StrCat("data:", p.mime_type, ";base64,", Base64Of(p));
          // Mistral documents the bare-string form; everyone else the object form.
          json image_url = dialect_ == Dialect::kMistral ? json(url) : json{{"url", url}};
          content.push_back({{"type", "image_url"}, {"image_url", image_url}});
        } else {
          content.push_back({{"type", "text"}, {"text", p.text}});
        }
      }
      messages.push_back({{"role", "user"}, {"content", content}});
    }
    json body = {{"model", settings_.model}, {"messages", messages}};
    body["response_format"] = {
        {"type", "json_schema"},
        {"json_schema",
         {{"name", prompt.schema_name}, {"strict", true}, {"schema", prompt.schema}}}};
    // Negative: leave it to the provider (reasoning models reject anything but their default).
    if (settings_.temperature >= 0) body["temperature"] = settings_.temperature;
    // Mistral names the seed random_seed; api.openai.com deprecates max_tokens.
    body[dialect_ == Dialect::kMistral ? "random_seed" : "seed"] = settings_.seed;
    body[dialect_ == Dialect::kOpenAiStrict ? "max_completion_tokens" : "max_tokens"] =
        settings_.max_tokens;
    HttpRequest request;
    request.url = JoinUrl(settings_.base_url, "/chat/completions");
    request.headers.emplace_back("Content-Type", "application/json");
    if (!settings_.api_key.empty()) {
      request.headers.emplace_back("Authorization", absl::StrCat("Bearer ", settings_.api_key));
    }
    request.body = body.dump();
    return request;
  }

  CallOutcome Interpret(const HttpResponse& response) const override {
    if (response.status != 200) return ClassifyHttpError(name(), response);
    json body = json::parse(response.body, nullptr, false);
    if (body.is_discarded() || !body.is_object()) {
      return Fail(absl::InternalError(
          absl::StrCat(name(), ": reply is not JSON: ", Trimmed(response.body, 120))));
    }
    CallOutcome out;
    if (const json* usage = Get(body, "usage")) {
      out.prompt_tokens = GetInt(*usage, "prompt_tokens");
      out.completion_tokens = GetInt(*usage, "completion_tokens");
    }
    const json* choices = Get(body, "choices");
    if (choices == nullptr || !choices->is_array() || choices->empty()) {
      out.status = absl::InternalError(absl::StrCat(name(), ": reply has no choices"));
      return out;
    }
    const json& choice = (*choices)[0];
    const json* message = Get(choice, "message");
    std::string refusal = message ? GetString(*message, "refusal") : "";
    std::string finish = GetString(choice, "finish_reason");
    if (!refusal.empty()) {
      out.status = absl::FailedPreconditionError(
          absl::StrCat(name(), ": the model refused: ", Trimmed(refusal)));
    } else if (finish == "length") {
      out.status = absl::DataLossError(
          absl::StrCat(name(), ": reply truncated at max_tokens=", settings_.max_tokens,
                       " (finish_reason length); raise the token limit"));
    } else if (finish == "content_filter") {
      out.status = absl::FailedPreconditionError(
          absl::StrCat(name(), ": reply blocked by the content filter"));
    } else if (message == nullptr || !Get(*message, "content") ||
               !Get(*message, "content")->is_string()) {
      out.status = absl::InternalError(absl::StrCat(name(), ": reply has no message content"));
    } else {
      out.text = GetString(*message, "content");
    }
    return out;
  }

 private:
  ProviderSettings settings_;
  Dialect dialect_;
};

// ---------------------------------------------------------------------------------------------
// Gemini generateContent.

class GeminiProvider : public Provider {
 public:
  GeminiProvider(ProviderSettings settings, bool openapi_only)
      : settings_(std::move(settings)), openapi_only_(openapi_only) {
    model_ = std::string(absl::StripPrefix(settings_.model, "models/"));
  }

  absl::string_view name() const override { return settings_.provider; }
  Dialect dialect() const override {
    return openapi_only_ ? Dialect::kGeminiOpenApi : Dialect::kGeminiJson;
  }
  std::optional<Dialect> fallback_dialect() const override {
    if (openapi_only_) return std::nullopt;
    return Dialect::kGeminiOpenApi;
  }

  HttpRequest BuildRequest(const Prompt& prompt, bool use_fallback) const override {
    json contents = json::array();
    for (const Message& m : prompt.messages) {
      json parts = json::array();
      for (const Part& p : m.parts) {
        if (!p.image.empty()) {
          parts.push_back({{"inline_data", {{"mime_type", p.mime_type}, {"data", Base64Of(p)}}}});
        } else {
          parts.push_back({{"text", p.text}});
        }
      }
      contents.push_back({{"role", m.assistant ? "model" : "user"}, {"parts", parts}});
    }
    json config = {{"responseMimeType", "application/json"},
                   {"seed", settings_.seed},
                   {"maxOutputTokens", settings_.max_tokens}};
    if (settings_.temperature >= 0) config["temperature"] = settings_.temperature;
    // responseJsonSchema and responseSchema are mutually exclusive (VLM_APIS.md §1.2).
    bool openapi = openapi_only_ || use_fallback;
    config[openapi ? "responseSchema" : "responseJsonSchema"] =
        openapi && !prompt.fallback_schema.is_null() ? prompt.fallback_schema : prompt.schema;
    json body = {{"contents", contents}, {"generationConfig", config}};
    if (!prompt.system.empty()) {
      body["systemInstruction"] = {{"parts", json::array({{{"text", prompt.system}}})}};
    }
    HttpRequest request;
    request.url =
        JoinUrl(settings_.base_url, absl::StrCat("/v1beta/models/", model_, ":generateContent"));
    request.headers.emplace_back("Content-Type", "application/json");
    if (!settings_.api_key.empty())
      request.headers.emplace_back("x-goog-api-key", settings_.api_key);
    request.body = body.dump();
    return request;
  }

  CallOutcome Interpret(const HttpResponse& response) const override {
    if (response.status != 200) {
      CallOutcome out = ClassifyHttpError(name(), response);
      // An API without JSON Schema support names the unknown field; retry with responseSchema.
      if (response.status == 400 && !openapi_only_ &&
          (absl::StrContains(response.body, "responseJsonSchema") ||
           absl::StrContains(response.body, "response_json_schema"))) {
        out.schema_rejected = true;
      }
      return out;
    }
    json body = json::parse(response.body, nullptr, false);
    if (body.is_discarded() || !body.is_object()) {
      return Fail(absl::InternalError(
          absl::StrCat(name(), ": reply is not JSON: ", Trimmed(response.body, 120))));
    }
    CallOutcome out;
    if (const json* usage = Get(body, "usageMetadata")) {
      out.prompt_tokens = GetInt(*usage, "promptTokenCount");
      out.completion_tokens =
          GetInt(*usage, "candidatesTokenCount") + GetInt(*usage, "thoughtsTokenCount");
    }
    if (const json* feedback = Get(body, "promptFeedback")) {
      std::string reason = GetString(*feedback, "blockReason");
      if (!reason.empty()) {
        out.status =
            absl::FailedPreconditionError(absl::StrCat(name(), ": prompt blocked (", reason, ")"));
        return out;
      }
    }
    const json* candidates = Get(body, "candidates");
    if (candidates == nullptr || !candidates->is_array() || candidates->empty()) {
      out.status = absl::InternalError(absl::StrCat(name(), ": reply has no candidates"));
      return out;
    }
    const json& candidate = (*candidates)[0];
    std::string finish = GetString(candidate, "finishReason");
    if (finish == "MAX_TOKENS") {
      out.status = absl::DataLossError(
          absl::StrCat(name(), ": reply truncated at maxOutputTokens=", settings_.max_tokens,
                       " (finishReason MAX_TOKENS); raise the token limit"));
      return out;
    }
    if (!finish.empty() && finish != "STOP" && finish != "FINISH_REASON_UNSPECIFIED") {
      // SAFETY, RECITATION, BLOCKLIST, PROHIBITED_CONTENT, SPII, IMAGE_SAFETY, OTHER, ...
      out.status = absl::FailedPreconditionError(
          absl::StrCat(name(), ": reply blocked (finishReason ", finish, ")"));
      return out;
    }
    const json* content = Get(candidate, "content");
    const json* parts = content ? Get(*content, "parts") : nullptr;
    if (parts == nullptr || !parts->is_array()) {
      out.status = absl::InternalError(absl::StrCat(name(), ": reply has no content parts"));
      return out;
    }
    for (const json& p : *parts) {
      const json* thought = Get(p, "thought");
      if (thought != nullptr && thought->is_boolean() && thought->get<bool>()) continue;
      out.text += GetString(p, "text");
    }
    if (out.text.empty()) {
      out.status = absl::InternalError(absl::StrCat(name(), ": reply has no text"));
    }
    return out;
  }

 private:
  ProviderSettings settings_;
  bool openapi_only_;
  std::string model_;
};

}  // namespace

std::optional<absl::Duration> ParseRetryAfter(const HttpResponse& response, absl::Time now) {
  double value = 0;
  std::string ms = response.Header("retry-after-ms");
  if (!ms.empty() && absl::SimpleAtod(ms, &value) && value >= 0) {
    return absl::Milliseconds(value);
  }
  std::string after = response.Header("retry-after");
  if (!after.empty()) {
    if (absl::SimpleAtod(after, &value) && value >= 0) return absl::Seconds(value);
    absl::Time when;
    std::string err;
    if (absl::ParseTime("%a, %d %b %Y %H:%M:%S", absl::StripSuffix(after, " GMT"),
                        absl::UTCTimeZone(), &when, &err)) {
      return when > now ? when - now : absl::ZeroDuration();
    }
  }
  // Gemini: {"error":{"details":[{"@type":"...RetryInfo","retryDelay":"19s"}]}}
  json body = json::parse(response.body, nullptr, false);
  const json* error = body.is_discarded() ? nullptr : Get(body, "error");
  const json* details = error ? Get(*error, "details") : nullptr;
  if (details != nullptr && details->is_array()) {
    for (const json& d : *details) {
      std::string delay = GetString(d, "retryDelay");
      absl::string_view digits = delay;
      if (absl::ConsumeSuffix(&digits, "s") && absl::SimpleAtod(digits, &value) && value >= 0) {
        return absl::Seconds(value);
      }
    }
  }
  return std::nullopt;
}

CallOutcome ClassifyHttpError(absl::string_view provider, const HttpResponse& response) {
  json body = json::parse(response.body, nullptr, false);
  json error = json::object();
  if (!body.is_discarded() && Get(body, "error") && Get(body, "error")->is_object()) {
    error = *Get(body, "error");
  }
  std::string detail = GetString(error, "message");
  if (detail.empty()) detail = Trimmed(response.body, 200);
  std::string what = absl::StrCat(provider, ": HTTP ", response.status, detail.empty() ? "" : ": ",
                                  Trimmed(detail));
  CallOutcome out;
  int s = response.status;
  if (s == 400 || s == 413 || s == 422) {
    out.status = absl::InvalidArgumentError(what);
  } else if (s == 401) {
    out.status = absl::UnauthenticatedError(what);
  } else if (s == 403) {
    out.status = absl::PermissionDeniedError(what);
  } else if (s == 404) {
    out.status = absl::NotFoundError(what);
  } else if (s == 408 || s == 409) {
    out.status = absl::UnavailableError(what);
    out.retryable = true;
  } else if (s == 429) {
    bool quota = IsOpenAiQuota(error) || IsGeminiDailyQuota(error);
    out.status = absl::ResourceExhaustedError(
        quota ? absl::StrCat(what, " (quota exhausted; not retried)") : what);
    out.retryable = !quota;
  } else if (s == 499) {
    out.status = absl::CancelledError(what);
  } else if (s >= 500 && s <= 599) {
    out.status = absl::UnavailableError(what);
    out.retryable = true;
  } else {
    out.status = absl::UnknownError(what);
  }
  if (out.retryable) out.retry_after = ParseRetryAfter(response, absl::Now());
  return out;
}

const RegistryOf<ProviderEntry>& ProviderRegistry() {
  static const RegistryOf<ProviderEntry>* const registry = [] {
    auto* r = new RegistryOf<ProviderEntry>("VLM provider");
    auto openai_dialect = [](Dialect d) {
      return [d](const Options&,
                 const ProviderSettings& s) -> absl::StatusOr<std::unique_ptr<Provider>> {
        return std::make_unique<OpenAiProvider>(s, d);
      };
    };
    auto gemini = [](bool openapi_only) {
      return
          [openapi_only](const Options&,
                         const ProviderSettings& s) -> absl::StatusOr<std::unique_ptr<Provider>> {
            return std::make_unique<GeminiProvider>(s, openapi_only);
          };
    };
    r->Add({{"openai",
             "OpenAI Chat Completions, strict json_schema",
             {},
             openai_dialect(Dialect::kOpenAiStrict)},
            "OPENAI_API_KEY",
            "api.openai.com"});
    r->Add({{"vllm",
             "vLLM's OpenAI-compatible server, guided decoding by json_schema",
             {},
             openai_dialect(Dialect::kVllm)},
            "OPENAI_API_KEY",
            ""});
    r->Add({{"llamacpp",
             "llama.cpp server, grammar from an inlined json_schema",
             {},
             openai_dialect(Dialect::kLlamaCpp)},
            "OPENAI_API_KEY",
            ""});
    r->Add({{"ollama",
             "Ollama's OpenAI-compatible endpoint, schema in response_format",
             {},
             openai_dialect(Dialect::kOllama)},
            "OPENAI_API_KEY",
            ""});
    r->Add({{"mistral",
             "Mistral chat completions (random_seed, image_url as a string)",
             {},
             openai_dialect(Dialect::kMistral)},
            "MISTRAL_API_KEY",
            "api.mistral.ai"});
    r->Add({{"gemini",
             "Gemini generateContent with responseJsonSchema, falling back to responseSchema",
             {},
             gemini(false)},
            "GEMINI_API_KEY",
            "googleapis.com"});
    r->Add({{"gemini-openapi",
             "Gemini generateContent with the OpenAPI responseSchema only",
             {},
             gemini(true)},
            "GEMINI_API_KEY",
            "googleapis.com"});
    return r;
  }();
  return *registry;
}

absl::StatusOr<std::string> ResolveProviderName(const VlmConfig& config) {
  std::string name = absl::AsciiStrToLower(config.provider);
  if (name == "openai" && absl::StrContains(config.base_url, "api.mistral.ai")) name = "mistral";
  absl::StatusOr<const ProviderEntry*> entry = ProviderRegistry().Get(name);
  if (!entry.ok()) return entry.status();
  return name;
}

absl::StatusOr<std::string> ResolveApiKey(const VlmConfig& config) {
  if (!config.api_key_file.empty()) {
    std::ifstream in(config.api_key_file);
    if (!in) {
      return absl::FailedPreconditionError(
          absl::StrCat("cannot read API key file ", config.api_key_file));
    }
    std::stringstream ss;
    ss << in.rdbuf();
    std::string key(absl::StripAsciiWhitespace(ss.str()));
    if (key.empty()) {
      return absl::FailedPreconditionError(
          absl::StrCat("API key file ", config.api_key_file, " is empty"));
    }
    return key;
  }
  absl::StatusOr<std::string> name = ResolveProviderName(config);
  if (!name.ok()) return name.status();
  const ProviderEntry& provider = *ProviderRegistry().Find(*name);
  const std::string env = config.api_key_env.empty() ? provider.api_key_env : config.api_key_env;
  const char* value = std::getenv(env.c_str());
  std::string key = value == nullptr ? "" : std::string(absl::StripAsciiWhitespace(value));
  // A hosted provider's own endpoint needs a key; a server of the user's speaking its dialect
  // (vLLM, llama.cpp, Ollama behind --base-url) may run without one. Without a key no
  // Authorization header is sent, and a server that wants one answers 401 (UNAUTHENTICATED).
  bool hosted_endpoint = config.base_url.empty();
  for (const ProviderEntry& e : ProviderRegistry().entries()) {
    hosted_endpoint = hosted_endpoint ||
                      (!e.hosted_host.empty() && absl::StrContains(config.base_url, e.hosted_host));
  }
  if (key.empty() && !provider.hosted_host.empty() && hosted_endpoint) {
    return absl::FailedPreconditionError(
        absl::StrCat("no API key for provider ", *name, ": set ", env, " or give a key file"));
  }
  return key;
}

absl::StatusOr<std::unique_ptr<Provider>> MakeProvider(const ProviderSettings& settings) {
  if (settings.base_url.empty()) return absl::InvalidArgumentError("VLM base URL is empty");
  if (settings.model.empty()) return absl::InvalidArgumentError("VLM model name is empty");
  return ProviderRegistry().Create(settings.provider, {}, settings);
}

}  // namespace symbolizer::vlm

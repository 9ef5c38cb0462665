// Provider wire formats, error mapping, retries, deadlines and the reply cache, over real HTTP:
// libcurl against a loopback server that checks every request and answers correct, malformed,
// truncated, refused, blocked, rate-limited, slow and failing replies.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/grounding/vlm/provider.h"
#include "core/grounding/vlm/reply_cache.h"
#include "core/grounding/vlm/schema.h"
#include "core/grounding/vlm/vlm_client.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/grounding/grounding_test_util.h"
#include "tests/testing/fake_vlm_server.h"

namespace symbolizer::vlm {
namespace {

using namespace ::symbolizer::testing;  // the fake VLM server
using ::testing::HasSubstr;

constexpr char kKey[] = "sk-test-key-123";

std::string OpenAiReply(const std::string& content, const std::string& finish = "stop") {
  json choice = {{"index", 0},
                 {"message", {{"role", "assistant"}, {"content", content}, {"refusal", nullptr}}},
                 {"finish_reason", finish}};
  return json{{"id", "c1"},
              {"object", "chat.completion"},
              {"choices", json::array({choice})},
              {"usage", {{"prompt_tokens", 11}, {"completion_tokens", 7}, {"total_tokens", 18}}}}
      .dump();
}

std::string GeminiReply(const std::string& text, const std::string& finish = "STOP") {
  json candidate = {{"content", {{"role", "model"}, {"parts", json::array({{{"text", text}}})}}},
                    {"finishReason", finish}};
  return json{{"candidates", json::array({candidate})},
              {"usageMetadata",
               {{"promptTokenCount", 13}, {"candidatesTokenCount", 5}, {"totalTokenCount", 18}}}}
      .dump();
}

const char kAnswer[] = R"({"objects":[{"name":"a","type":"block"}]})";

Vocabulary Blocks() {
  return ::symbolizer::testing::LoadDomain(::symbolizer::testing::ProdgDir("blocksworld") +
                                           "/domain.pddl")
      .vocabulary();
}

// A small two-turn prompt: one example (image + answer) and the query image.
Prompt TestPrompt(Dialect dialect, std::optional<Dialect> fallback, const std::string& image) {
  Prompt p;
  p.system = "system text";
  p.schema_name = "objects";
  p.schema = ObjectsSchema(Blocks(), dialect);
  if (fallback) p.fallback_schema = ObjectsSchema(Blocks(), *fallback);
  Message example;
  example.parts = {TextPart("list objects"), ImagePart(image + "example", "image/png")};
  Message answer;
  answer.assistant = true;
  answer.parts = {TextPart(kAnswer)};
  Message query;
  query.parts = {TextPart("list objects"), ImagePart(image, "image/jpeg")};
  p.messages = {example, answer, query};
  return p;
}

// Two retries, millisecond backoff: waits in these tests come from the server or the deadline.
std::unique_ptr<VlmClient> MakeClient(const std::string& provider_name, const std::string& base_url,
                                      std::unique_ptr<ReplyCache> cache = nullptr,
                                      absl::Duration timeout = absl::Seconds(10),
                                      const std::string& key = kKey) {
  ProviderSettings settings{provider_name, base_url, "test-model", key, 0.25, 42, 512};
  auto provider = MakeProvider(settings);
  EXPECT_TRUE(provider.ok()) << provider.status();
  RetryPolicy retry;
  retry.max_retries = 2;
  retry.base_delay = absl::Milliseconds(5);
  retry.max_delay = absl::Milliseconds(20);
  return std::make_unique<VlmClient>(*std::move(provider), MakeCurlTransport(), std::move(cache),
                                     retry, timeout, 1);
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// A fake JPEG payload: the bytes only have to survive base64 unchanged.
const std::string kImage =
    std::string("\xFF\xD8\xFF\xE0", 4) + std::string(300, '\x7F') + "\x01\x02";

TEST(WireTest, OpenAiRequestIsStrictMultiTurnWithDataUrlImages) {
  FakeVlmServer server([](const ReceivedRequest& r) {
    EXPECT_EQ(r.method, "POST");
    EXPECT_EQ(r.path, "/v1/chat/completions");
    EXPECT_EQ(r.Header("authorization"), absl::StrCat("Bearer ", kKey));
    EXPECT_EQ(r.Header("content-type"), "application/json");
    json body = json::parse(r.body, nullptr, false);
    EXPECT_FALSE(body.is_discarded());
    EXPECT_EQ(body["model"], "test-model");
    EXPECT_EQ(body["temperature"], 0.25);
    EXPECT_EQ(body["seed"], 42);
    EXPECT_EQ(body["max_completion_tokens"], 512);
    EXPECT_FALSE(body.contains("max_tokens"));
    const json& rf = body["response_format"];
    EXPECT_EQ(rf["type"], "json_schema");
    EXPECT_EQ(rf["json_schema"]["name"], "objects");
    EXPECT_EQ(rf["json_schema"]["strict"], true);
    EXPECT_EQ(rf["json_schema"]["schema"], ObjectsSchema(Blocks(), Dialect::kOpenAiStrict));
    const json& m = body["messages"];
    EXPECT_EQ(m.size(), 4u);
    EXPECT_EQ(m[0]["role"], "system");
    EXPECT_EQ(m[0]["content"], "system text");
    EXPECT_EQ(m[1]["role"], "user");
    EXPECT_EQ(m[2]["role"], "assistant");
    EXPECT_EQ(m[2]["content"], kAnswer);
    EXPECT_EQ(m[3]["role"], "user");
    EXPECT_EQ(m[3]["content"][0]["type"], "text");
    EXPECT_EQ(m[3]["content"][1]["type"], "image_url");
    std::string url = m[3]["content"][1]["image_url"]["url"];
    EXPECT_TRUE(absl::StartsWith(url, "data:image/jpeg;base64,")) << url.substr(0, 40);
    std::string decoded;
    EXPECT_TRUE(absl::Base64Unescape(url.substr(23), &decoded));
    EXPECT_EQ(decoded, kImage);
    std::string example_url = m[1]["content"][1]["image_url"]["url"];
    EXPECT_TRUE(absl::StartsWith(example_url, "data:image/png;base64,"));
    return FakeResponse{200, {}, OpenAiReply(kAnswer)};
  });
  auto client = MakeClient("openai", server.url() + "/v1/");
  auto done = client->Complete(TestPrompt(Dialect::kOpenAiStrict, std::nullopt, kImage),
                               Deadline::In(absl::Seconds(10)));
  ASSERT_TRUE(done.ok()) << done.status();
  EXPECT_EQ(done->text, kAnswer);
  EXPECT_EQ(done->usage.vlm_calls, 1);
  EXPECT_EQ(done->usage.prompt_tokens, 11);
  EXPECT_EQ(done->usage.completion_tokens, 7);
  EXPECT_EQ(server.request_count(), 1);
}

TEST(WireTest, MistralAndLocalServerQuirks) {
  FakeVlmServer server([](const ReceivedRequest& r) {
    json body = json::parse(r.body, nullptr, false);
    EXPECT_EQ(body["random_seed"], 42);
    EXPECT_FALSE(body.contains("seed"));
    EXPECT_EQ(body["max_tokens"], 512);
    // Mistral: image_url is the bare data-URL string.
    EXPECT_TRUE(body["messages"][3]["content"][1]["image_url"].is_string());
    // Inline enums only (undocumented $ref support).
    EXPECT_FALSE(body["response_format"]["json_schema"]["schema"].contains("$defs"));
    return FakeResponse{200, {}, OpenAiReply(kAnswer)};
  });
  auto client = MakeClient("mistral", server.url() + "/v1");
  auto done = client->Complete(TestPrompt(Dialect::kMistral, std::nullopt, kImage),
                               Deadline::In(absl::Seconds(10)));
  ASSERT_TRUE(done.ok()) << done.status();

  // llama.cpp: no key needed, nested json_schema form, explicit seed.
  server.set_handler([](const ReceivedRequest& r) {
    json body = json::parse(r.body, nullptr, false);
    EXPECT_EQ(r.Header("authorization"), "");
    EXPECT_TRUE(body["response_format"]["json_schema"]["schema"].is_object());
    EXPECT_EQ(body["seed"], 42);
    EXPECT_TRUE(body["messages"][3]["content"][1]["image_url"].is_object());
    return FakeResponse{200, {}, OpenAiReply(kAnswer)};
  });
  auto local = MakeClient("llamacpp", server.url() + "/v1", nullptr, absl::Seconds(10), "");
  EXPECT_TRUE(local
                  ->Complete(TestPrompt(Dialect::kLlamaCpp, std::nullopt, kImage),
                             Deadline::In(absl::Seconds(10)))
                  .ok());
}

TEST(WireTest, GeminiRequestUsesContentsInlineDataAndJsonSchema) {
  FakeVlmServer server([](const ReceivedRequest& r) {
    EXPECT_EQ(r.path, "/v1beta/models/test-model:generateContent");
    EXPECT_EQ(r.Header("x-goog-api-key"), kKey);
    EXPECT_EQ(r.Header("authorization"), "");
    json body = json::parse(r.body, nullptr, false);
    EXPECT_EQ(body["systemInstruction"]["parts"][0]["text"], "system text");
    const json& c = body["contents"];
    EXPECT_EQ(c.size(), 3u);
    EXPECT_EQ(c[0]["role"], "user");
    EXPECT_EQ(c[1]["role"], "model");
    EXPECT_EQ(c[1]["parts"][0]["text"], kAnswer);
    EXPECT_EQ(c[2]["role"], "user");
    const json& inline_data = c[2]["parts"][1]["inline_data"];
    EXPECT_EQ(inline_data["mime_type"], "image/jpeg");
    std::string decoded;
    EXPECT_TRUE(absl::Base64Unescape(inline_data["data"].get<std::string>(), &decoded));
    EXPECT_EQ(decoded, kImage);
    EXPECT_EQ(c[0]["parts"][1]["inline_data"]["mime_type"], "image/png");
    const json& g = body["generationConfig"];
    EXPECT_EQ(g["responseMimeType"], "application/json");
    EXPECT_EQ(g["responseJsonSchema"], ObjectsSchema(Blocks(), Dialect::kGeminiJson));
    EXPECT_FALSE(g.contains("responseSchema"));
    EXPECT_EQ(g["temperature"], 0.25);
    EXPECT_EQ(g["seed"], 42);
    EXPECT_EQ(g["maxOutputTokens"], 512);
    return FakeResponse{200, {}, GeminiReply(kAnswer)};
  });
  auto client = MakeClient("gemini", server.url());
  auto done = client->Complete(TestPrompt(Dialect::kGeminiJson, Dialect::kGeminiOpenApi, kImage),
                               Deadline::In(absl::Seconds(10)));
  ASSERT_TRUE(done.ok()) << done.status();
  EXPECT_EQ(done->text, kAnswer);
  EXPECT_EQ(done->usage.prompt_tokens, 13);
  EXPECT_EQ(done->usage.completion_tokens, 5);
}

TEST(WireTest, GeminiFallsBackToResponseSchemaOnce) {
  FakeVlmServer server([](const ReceivedRequest& r) {
    json g = json::parse(r.body, nullptr, false)["generationConfig"];
    if (g.contains("responseJsonSchema")) {
      return FakeResponse{400,
                          {},
                          R"({"error":{"code":400,"message":"Invalid JSON payload received. )"
                          R"(Unknown name \"responseJsonSchema\" at 'generation_config'",)"
                          R"("status":"INVALID_ARGUMENT"}})"};
    }
    EXPECT_EQ(g["responseSchema"], ObjectsSchema(Blocks(), Dialect::kGeminiOpenApi));
    EXPECT_EQ(g["responseSchema"]["type"], "OBJECT");
    return FakeResponse{200, {}, GeminiReply(kAnswer)};
  });
  auto client = MakeClient("gemini", server.url());
  Prompt prompt = TestPrompt(Dialect::kGeminiJson, Dialect::kGeminiOpenApi, kImage);
  auto first = client->Complete(prompt, Deadline::In(absl::Seconds(10)));
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(server.request_count(), 2);
  auto second = client->Complete(prompt, Deadline::In(absl::Seconds(10)));
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_EQ(server.request_count(), 3);  // straight to responseSchema
}

struct ErrorCase {
  std::string name;
  std::string provider;
  FakeResponse response;
  absl::StatusCode code;
  int requests;  // how many the client makes (max_retries = 2)
  std::string message;
};

class ErrorTest : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ErrorTest, MapsToCodeAndRetriesOnlyWhatIsTransient) {
  const ErrorCase& c = GetParam();
  FakeVlmServer server([&](const ReceivedRequest&) { return c.response; });
  bool gemini = c.provider == "gemini";
  auto client = MakeClient(c.provider, gemini ? server.url() : server.url() + "/v1");
  Dialect d = gemini ? Dialect::kGeminiJson : Dialect::kOpenAiStrict;
  auto done =
      client->Complete(TestPrompt(d, std::nullopt, kImage), Deadline::In(absl::Seconds(20)));
  EXPECT_EQ(done.status().code(), c.code) << done.status();
  EXPECT_THAT(std::string(done.status().message()), HasSubstr(c.message));
  EXPECT_THAT(std::string(done.status().message()), ::testing::Not(HasSubstr(kKey)));
  EXPECT_EQ(server.request_count(), c.requests);
}

std::vector<ErrorCase> ErrorCases() {
  using C = absl::StatusCode;
  std::string openai_refusal =
      json{{"choices", json::array({{{"message",
                                      {{"role", "assistant"},
                                       {"content", nullptr},
                                       {"refusal", "I can't help with that."}}},
                                     {"finish_reason", "stop"}}})}}
          .dump();
  std::string gemini_blocked = json{{"promptFeedback", {{"blockReason", "SAFETY"}}}}.dump();
  std::string quota =
      R"({"error":{"message":"You exceeded your current quota","type":"insufficient_quota","code":"insufficient_quota"}})";
  std::string daily =
      R"({"error":{"code":429,"status":"RESOURCE_EXHAUSTED","message":"Quota exceeded","details":[)"
      R"({"@type":"type.googleapis.com/google.rpc.QuotaFailure","violations":[{"quotaId":"GenerateRequestsPerDayPerProjectPerModel-FreeTier"}]},)"
      R"({"@type":"type.googleapis.com/google.rpc.RetryInfo","retryDelay":"52758s"}]}})";
  return {
      {"openai_malformed", "openai", {200, {}, "<html>oops</html>"}, C::kInternal, 1, "not JSON"},
      {"openai_content_not_json",
       "openai",
       {200, {}, OpenAiReply("{\"objects\": [")},
       C::kOk,
       1,
       ""},
      {"openai_truncated",
       "openai",
       {200, {}, OpenAiReply("{\"obj", "length")},
       C::kDataLoss,
       1,
       "truncated"},
      {"openai_refused",
       "openai",
       {200, {}, openai_refusal},
       C::kFailedPrecondition,
       1,
       "refused: I can't help"},
      {"openai_filtered",
       "openai",
       {200, {}, OpenAiReply("", "content_filter")},
       C::kFailedPrecondition,
       1,
       "content filter"},
      {"gemini_truncated",
       "gemini",
       {200, {}, GeminiReply("{\"obj", "MAX_TOKENS")},
       C::kDataLoss,
       1,
       "MAX_TOKENS"},
      {"gemini_safety",
       "gemini",
       {200, {}, GeminiReply("", "SAFETY")},
       C::kFailedPrecondition,
       1,
       "SAFETY"},
      {"gemini_prompt_blocked",
       "gemini",
       {200, {}, gemini_blocked},
       C::kFailedPrecondition,
       1,
       "prompt blocked"},
      {"gemini_no_candidates", "gemini", {200, {}, "{}"}, C::kInternal, 1, "no candidates"},
      {"openai_400",
       "openai",
       {400, {}, R"({"error":{"message":"bad schema"}})"},
       C::kInvalidArgument,
       1,
       "bad schema"},
      {"openai_401",
       "openai",
       {401, {}, R"({"error":{"message":"bad key"}})"},
       C::kUnauthenticated,
       1,
       "HTTP 401"},
      {"gemini_403",
       "gemini",
       {403, {}, R"({"error":{"code":403,"message":"denied"}})"},
       C::kPermissionDenied,
       1,
       "denied"},
      {"openai_404", "openai", {404, {}, "{}"}, C::kNotFound, 1, "HTTP 404"},
      {"openai_quota", "openai", {429, {}, quota}, C::kResourceExhausted, 1, "not retried"},
      {"gemini_daily_quota", "gemini", {429, {}, daily}, C::kResourceExhausted, 1, "not retried"},
      {"openai_rate_limited",
       "openai",
       {429, {}, R"({"error":{"message":"Rate limit reached"}})"},
       C::kResourceExhausted,
       3,
       "gave up after 3 attempts"},
      {"openai_500", "openai", {500, {}, "internal"}, C::kUnavailable, 3, "HTTP 500"},
      {"gemini_503",
       "gemini",
       {503, {}, R"({"error":{"code":503,"message":"overloaded"}})"},
       C::kUnavailable,
       3,
       "overloaded"},
  };
}

INSTANTIATE_TEST_SUITE_P(Replies, ErrorTest, ::testing::ValuesIn(ErrorCases()),
                         [](const auto& info) { return info.param.name; });

TEST(WireTest, RetryAfterIsHonouredThenSucceeds) {
  int calls = 0;
  FakeVlmServer server([&](const ReceivedRequest&) {
    if (calls++ == 0) {
      return FakeResponse{429, {{"Retry-After", "1"}}, R"({"error":{"message":"slow down"}})"};
    }
    return FakeResponse{200, {}, OpenAiReply(kAnswer)};
  });
  auto client = MakeClient("openai", server.url() + "/v1");
  auto start = std::chrono::steady_clock::now();
  auto done = client->Complete(TestPrompt(Dialect::kOpenAiStrict, std::nullopt, kImage),
                               Deadline::In(absl::Seconds(10)));
  ASSERT_TRUE(done.ok()) << done.status();
  EXPECT_GE(Seconds(start), 1.0);  // the backoff alone would be <= 20 ms
  EXPECT_EQ(done->usage.vlm_calls, 2);
  EXPECT_EQ(server.request_count(), 2);
}

TEST(WireTest, GeminiRetryInfoDelayIsHonoured) {
  int calls = 0;
  FakeVlmServer server([&](const ReceivedRequest&) {
    if (calls++ == 0) {
      return FakeResponse{429,
                          {},
                          R"({"error":{"code":429,"message":"rate","details":[{"@type":)"
                          R"("type.googleapis.com/google.rpc.RetryInfo","retryDelay":"0.4s"}]}})"};
    }
    return FakeResponse{200, {}, GeminiReply(kAnswer)};
  });
  auto client = MakeClient("gemini", server.url());
  auto start = std::chrono::steady_clock::now();
  auto done = client->Complete(TestPrompt(Dialect::kGeminiJson, std::nullopt, kImage),
                               Deadline::In(absl::Seconds(10)));
  ASSERT_TRUE(done.ok()) << done.status();
  EXPECT_GE(Seconds(start), 0.4);
}

TEST(WireTest, NoRetryWhoseWaitPassesTheDeadline) {
  FakeVlmServer server([](const ReceivedRequest&) {
    return FakeResponse{429, {{"Retry-After", "5"}}, R"({"error":{"message":"slow down"}})"};
  });
  auto client = MakeClient("openai", server.url() + "/v1");
  auto start = std::chrono::steady_clock::now();
  auto done = client->Complete(TestPrompt(Dialect::kOpenAiStrict, std::nullopt, kImage),
                               Deadline::In(absl::Seconds(1)));
  EXPECT_EQ(done.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(done.status().message()), HasSubstr("would pass the deadline"));
  EXPECT_LT(Seconds(start), 0.9);
  EXPECT_EQ(server.request_count(), 1);
}

TEST(WireTest, SlowServerHitsTheDeadline) {
  FakeVlmServer server([](const ReceivedRequest&) {
    return FakeResponse{200, {}, OpenAiReply(kAnswer), absl::Seconds(5)};
  });
  auto client = MakeClient("openai", server.url() + "/v1");
  auto start = std::chrono::steady_clock::now();
  auto done = client->Complete(TestPrompt(Dialect::kOpenAiStrict, std::nullopt, kImage),
                               Deadline::In(absl::Milliseconds(400)));
  EXPECT_EQ(done.status().code(), absl::StatusCode::kDeadlineExceeded) << done.status();
  EXPECT_LT(Seconds(start), 2.0);
  EXPECT_GE(Seconds(start), 0.35);
  EXPECT_EQ(server.request_count(), 1);
}

TEST(WireTest, PerCallTimeoutIsRetriedWithinTheDeadline) {
  int calls = 0;
  FakeVlmServer server([&](const ReceivedRequest&) {
    absl::Duration delay = calls++ == 0 ? absl::Seconds(3) : absl::ZeroDuration();
    return FakeResponse{200, {}, OpenAiReply(kAnswer), delay};
  });
  auto client = MakeClient("openai", server.url() + "/v1", nullptr, absl::Milliseconds(300));
  auto done = client->Complete(TestPrompt(Dialect::kOpenAiStrict, std::nullopt, kImage),
                               Deadline::In(absl::Seconds(10)));
  ASSERT_TRUE(done.ok()) << done.status();
  EXPECT_EQ(done->usage.vlm_calls, 2);
}

TEST(WireTest, ConnectionRefusedIsUnavailable) {
  int port;
  {
    FakeVlmServer server([](const ReceivedRequest&) { return FakeResponse{}; });
    port = server.port();
  }  // closed: nothing listens there now
  auto client = MakeClient("openai", absl::StrCat("http://127.0.0.1:", port, "/v1"));
  auto done = client->Complete(TestPrompt(Dialect::kOpenAiStrict, std::nullopt, kImage),
                               Deadline::In(absl::Seconds(10)));
  EXPECT_EQ(done.status().code(), absl::StatusCode::kUnavailable) << done.status();
  EXPECT_THAT(std::string(done.status().message()), HasSubstr("gave up after 3 attempts"));
}

std::string TempDir(const std::string& name) {
  std::string dir = absl::StrCat(::testing::TempDir(), "/vlm_wire_", name, "_", getpid());
  std::filesystem::remove_all(dir);
  return dir;
}

int CountFiles(const std::string& dir, const std::string& suffix) {
  int n = 0;
  if (!std::filesystem::exists(dir)) return 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && absl::EndsWith(e.path().string(), suffix)) ++n;
  }
  return n;
}

TEST(CacheTest, RecordThenReplayWithZeroHttpCalls) {
  std::string dir = TempDir("record");
  FakeVlmServer server([](const ReceivedRequest&) {
    return FakeResponse{200, {}, OpenAiReply(kAnswer)};
  });
  Prompt prompt = TestPrompt(Dialect::kOpenAiStrict, std::nullopt, kImage);
  {
    auto cache = ReplyCache::Open(dir, CacheMode::kRecord);
    ASSERT_TRUE(cache.ok()) << cache.status();
    auto client = MakeClient("openai", server.url() + "/v1", *std::move(cache));
    auto first = client->Complete(prompt, Deadline::In(absl::Seconds(10)));
    ASSERT_TRUE(first.ok()) << first.status();
    EXPECT_EQ(first->usage.vlm_calls, 1);
    auto again = client->Complete(prompt, Deadline::In(absl::Seconds(10)));
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->usage.cache_hits, 1);
    EXPECT_EQ(again->usage.vlm_calls, 0);
  }
  EXPECT_EQ(server.request_count(), 1);
  EXPECT_EQ(CountFiles(dir, ".json"), 1);
  EXPECT_EQ(CountFiles(dir, ""), 1);  // no temporary files left behind
  // The key is not part of the cache key, and replay needs no server at all.
  server.set_handler([](const ReceivedRequest&) {
    ADD_FAILURE() << "replay made an HTTP call";
    return FakeResponse{500, {}, ""};
  });
  auto cache = ReplyCache::Open(dir, CacheMode::kReplay);
  ASSERT_TRUE(cache.ok());
  auto replay = MakeClient("openai", server.url() + "/v1", *std::move(cache), absl::Seconds(10),
                           "another-key");
  auto done = replay->Complete(prompt, Deadline::In(absl::Seconds(10)));
  ASSERT_TRUE(done.ok()) << done.status();
  EXPECT_EQ(done->text, kAnswer);
  EXPECT_EQ(done->usage.cache_hits, 1);
  EXPECT_EQ(done->usage.vlm_calls, 0);
  // A request never recorded is a clear error in replay mode.
  Prompt other = prompt;
  other.system = "different";
  auto miss = replay->Complete(other, Deadline::In(absl::Seconds(10)));
  EXPECT_EQ(miss.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(miss.status().message()), HasSubstr("replay mode"));
  EXPECT_EQ(server.request_count(), 1);
}

TEST(CacheTest, FailuresAreNotRecordedAndModesAreChecked) {
  std::string dir = TempDir("failures");
  FakeVlmServer server([](const ReceivedRequest&) {
    return FakeResponse{200, {}, OpenAiReply("{\"obj", "length")};
  });
  auto cache = ReplyCache::Open(dir, CacheMode::kRecord);
  ASSERT_TRUE(cache.ok());
  auto client = MakeClient("openai", server.url() + "/v1", *std::move(cache));
  EXPECT_FALSE(client
                   ->Complete(TestPrompt(Dialect::kOpenAiStrict, std::nullopt, kImage),
                              Deadline::In(absl::Seconds(10)))
                   .ok());
  EXPECT_EQ(CountFiles(dir, ".json"), 0);
  EXPECT_EQ(ReplyCache::Open(TempDir("missing"), CacheMode::kReplay).status().code(),
            absl::StatusCode::kNotFound);
  EXPECT_EQ(ParseCacheMode("sometimes").status().code(), absl::StatusCode::kInvalidArgument);
  // A corrupt entry is reported, not served.
  std::string key = ReplyCache::Key("u", "b");
  std::filesystem::create_directories(dir + "/" + key.substr(0, 2));
  { std::ofstream(dir + "/" + key.substr(0, 2) + "/" + key + ".json") << "{truncated"; }
  auto replay = ReplyCache::Open(dir, CacheMode::kReplay);
  ASSERT_TRUE(replay.ok());
  EXPECT_EQ((*replay)->Lookup(key).status().code(), absl::StatusCode::kDataLoss);
}

TEST(ProviderTest, ApiKeysComeFromFileOrEnvironmentAndAreRequiredForHostedProviders) {
  VlmConfig config;
  config.provider = "openai";
  config.api_key_env = "SYMBOLIZER_TEST_UNSET_KEY_VAR";
  auto missing = ResolveApiKey(config);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("SYMBOLIZER_TEST_UNSET_KEY_VAR"));
  config.base_url = "https://api.openai.com/v1";
  EXPECT_EQ(ResolveApiKey(config).status().code(), absl::StatusCode::kFailedPrecondition);
  // A local server speaking the OpenAI or Gemini dialect needs no key.
  config.base_url = "http://127.0.0.1:8000/v1";
  EXPECT_TRUE(ResolveApiKey(config).ok());
  config.provider = "gemini";
  EXPECT_TRUE(ResolveApiKey(config).ok());
  config.base_url = "https://generativelanguage.googleapis.com";
  EXPECT_EQ(ResolveApiKey(config).status().code(), absl::StatusCode::kFailedPrecondition);
  config.base_url = "";
  config.provider = "vllm";
  EXPECT_TRUE(ResolveApiKey(config).ok());  // local servers need none
  setenv("SYMBOLIZER_TEST_KEY_VAR", " from-env \n", 1);
  config.api_key_env = "SYMBOLIZER_TEST_KEY_VAR";
  EXPECT_EQ(*ResolveApiKey(config), "from-env");
  std::string file = TempDir("keyfile");
  std::ofstream(file) << "from-file\n";
  config.api_key_file = file;
  EXPECT_EQ(*ResolveApiKey(config), "from-file");
  config.provider = "openai";
  config.base_url = "https://api.mistral.ai/v1";
  EXPECT_EQ(*ResolveProviderName(config), "mistral");
  config.provider = "claude";
  EXPECT_EQ(ResolveProviderName(config).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ProviderTest, NegativeTemperatureIsNotSent) {
  for (const char* name : {"openai", "gemini"}) {
    ProviderSettings settings{name, "http://h/v1", "m", "k", -1, 3, 100};
    auto provider = MakeProvider(settings);
    ASSERT_TRUE(provider.ok());
    json body = json::parse(
        (*provider)
            ->BuildRequest(TestPrompt(Dialect::kOpenAiStrict, std::nullopt, kImage), false)
            .body,
        nullptr, false);
    json config = std::string(name) == "gemini" ? body["generationConfig"] : body;
    EXPECT_FALSE(config.contains("temperature")) << name;
    EXPECT_EQ(config["seed"], 3) << name;
  }
}

TEST(ProviderTest, RetryAfterForms) {
  HttpResponse r;
  r.headers = {{"retry-after-ms", "250"}};
  EXPECT_EQ(*ParseRetryAfter(r, absl::Now()), absl::Milliseconds(250));
  r.headers = {{"retry-after", "7"}};
  EXPECT_EQ(*ParseRetryAfter(r, absl::Now()), absl::Seconds(7));
  r.headers = {{"retry-after", "Wed, 21 Oct 2015 07:28:10 GMT"}};
  absl::Time now = absl::FromUnixSeconds(1445412480);  // 07:28:00
  EXPECT_EQ(*ParseRetryAfter(r, now), absl::Seconds(10));
  r.headers = {};
  r.body = R"({"error":{"details":[{"retryDelay":"19s"}]}})";
  EXPECT_EQ(*ParseRetryAfter(r, absl::Now()), absl::Seconds(19));
  r.body = "{}";
  EXPECT_FALSE(ParseRetryAfter(r, absl::Now()).has_value());
}

}  // namespace
}  // namespace symbolizer::vlm

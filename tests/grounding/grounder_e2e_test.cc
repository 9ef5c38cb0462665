// End to end: ProDG images grounded through the VLM grounder over both wire formats (OpenAI
// Chat Completions and Gemini generateContent). The loopback server plays a perfect VLM: it checks
// each request (multi-turn examples, none from the query's own problem, schema enums built from
// the query's objects, JPEG data) and answers the problem's ground truth in the provider's
// format. Also: record + replay through the grounder, and bad replies surfacing as errors.
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/grounding/vlm/image.h"
#include "core/grounding/vlm/reply_parser.h"
#include "core/grounding/vlm/vlm_grounder.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/grounding/grounding_test_util.h"
#include "tests/testing/fake_vlm_server.h"

namespace symbolizer {
namespace {

using ::nlohmann::json;
using namespace ::symbolizer::testing;  // the fake VLM server, ProDG fixtures
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAreArray;

constexpr int kExamples = 2;

std::string KeyFile() {
  std::string path = absl::StrCat(::testing::TempDir(), "/vlm_e2e_key_", getpid());
  std::ofstream(path) << "e2e-secret-key\n";
  return path;
}

// What the fake VLM knows: the query's ground truth, and the prepared bytes of its image.
struct Scene {
  std::mutex mu;
  Vocabulary vocabulary;
  ProdgCase truth;
  std::string query_image;  // as the grounder sends it
  std::string provider;
  std::vector<std::string> stages;
};

json SchemaOf(const json& body, bool gemini) {
  return gemini ? body["generationConfig"]["responseJsonSchema"]
                : body["response_format"]["json_schema"]["schema"];
}

std::string StageOf(const json& schema) {
  if (schema["properties"].contains("objects")) return "objects";
  for (const auto& [name, node] : schema["properties"].items()) {
    if (node.contains("items") && node["items"]["properties"].contains("negated")) return "goal";
  }
  return "atoms";
}

// Image payloads of the user turns, in order ("" for a turn without an image).
std::vector<std::string> UserImages(const json& body, bool gemini) {
  std::vector<std::string> images;
  const json& turns = gemini ? body["contents"] : body["messages"];
  for (const json& t : turns) {
    if (t["role"] != "user") continue;
    std::string image;
    const json& parts = gemini ? t["parts"] : t["content"];
    if (!parts.is_array()) continue;
    for (const json& p : parts) {
      std::string b64;
      if (gemini && p.contains("inline_data")) {
        EXPECT_EQ(p["inline_data"]["mime_type"], "image/jpeg");
        b64 = p["inline_data"]["data"];
      } else if (!gemini && p["type"] == "image_url") {
        std::string url = p["image_url"]["url"];
        EXPECT_TRUE(absl::StartsWith(url, "data:image/jpeg;base64,"));
        b64 = url.substr(url.find(',') + 1);
      }
      if (!b64.empty()) {
        EXPECT_TRUE(absl::Base64Unescape(b64, &image));
      }
    }
    images.push_back(image);
  }
  return images;
}

FakeResponse Answer(Scene* scene, const ReceivedRequest& r) {
  std::lock_guard<std::mutex> lock(scene->mu);
  bool gemini = scene->provider == "gemini";
  json body = json::parse(r.body, nullptr, false);
  EXPECT_FALSE(body.is_discarded());
  if (gemini) {
    EXPECT_EQ(r.Header("x-goog-api-key"), "e2e-secret-key");
  } else {
    EXPECT_EQ(r.Header("authorization"), "Bearer e2e-secret-key");
  }
  json schema = SchemaOf(body, gemini);
  std::string stage = StageOf(schema);
  scene->stages.push_back(stage);
  // Multi-turn: system, k x (user, assistant), user.
  const json& turns = gemini ? body["contents"] : body["messages"];
  size_t offset = gemini ? 0 : 1;
  if (!gemini) {
    EXPECT_EQ(turns[0]["role"], "system");
  }
  if (gemini) {
    EXPECT_TRUE(body["systemInstruction"]["parts"][0]["text"].is_string());
  }
  EXPECT_EQ(turns.size(), offset + 2 * kExamples + 1) << stage;
  for (size_t i = offset; i < turns.size(); ++i) {
    bool answer_turn = (i - offset) % 2 == 1;
    EXPECT_EQ(turns[i]["role"], answer_turn ? (gemini ? "model" : "assistant") : "user");
  }
  std::vector<std::string> images = UserImages(body, gemini);
  if (stage == "goal") {
    // Goals come from the instruction text; no images anywhere.
    for (const std::string& image : images) EXPECT_EQ(image, "");
    std::string last = gemini ? turns.back()["parts"][0]["text"].get<std::string>()
                              : turns.back()["content"][0]["text"].get<std::string>();
    EXPECT_THAT(last, HasSubstr(scene->truth.instruction));
  } else {
    EXPECT_EQ(images.back(), scene->query_image) << "the query image is not the last user turn";
    for (size_t i = 0; i + 1 < images.size(); ++i) {
      EXPECT_FALSE(images[i].empty());
      EXPECT_NE(images[i], scene->query_image) << "an example is the query's own problem";
    }
  }
  json answer;
  if (stage == "objects") {
    answer = vlm::ObjectsAnswer(scene->truth.objects);
  } else {
    // Every argument enum offers exactly the query's objects of fitting type.
    std::set<std::string> offered;
    std::vector<std::string> predicates;
    for (const auto& [name, node] : schema["properties"].items()) {
      predicates.push_back(name);
      if (!node.contains("items")) continue;
      for (const auto& [slot, arg] : node["items"]["properties"].items()) {
        if (slot == "negated") continue;
        json resolved = arg;
        if (arg.contains("$ref")) {
          resolved = schema["$defs"][arg["$ref"].get<std::string>().substr(8)];
        }
        for (const json& v : resolved["enum"]) offered.insert(v.get<std::string>());
      }
    }
    std::set<std::string> names;
    for (const Object& o : scene->truth.objects) names.insert(o.name);
    EXPECT_EQ(offered, names);
    answer = stage == "goal"
                 ? vlm::AtomsAnswer(scene->vocabulary, predicates, scene->truth.goal, true)
                 : vlm::AtomsAnswer(scene->vocabulary, predicates, scene->truth.atoms, false);
  }
  std::string text = answer.dump();
  std::string reply;
  if (gemini) {
    reply =
        json{{"candidates",
              json::array(
                  {{{"content", {{"role", "model"}, {"parts", json::array({{{"text", text}}})}}},
                    {"finishReason", "STOP"}}})},
             {"usageMetadata", {{"promptTokenCount", 100}, {"candidatesTokenCount", 10}}}}
            .dump();
  } else {
    reply = json{{"choices", json::array({{{"message", {{"role", "assistant"}, {"content", text}}},
                                           {"finish_reason", "stop"}}})},
                 {"usage", {{"prompt_tokens", 100}, {"completion_tokens", 10}}}}
                .dump();
  }
  return FakeResponse{200, {}, reply};
}

VlmConfig ConfigFor(const std::string& provider, const std::string& server_url,
                    const std::string& domain) {
  VlmConfig config;
  config.provider = provider;
  config.base_url = provider == "gemini" ? server_url : server_url + "/v1";
  config.model = "fake-vlm";
  config.api_key_file = KeyFile();
  config.examples_dir = ProdgDir(domain);
  config.num_examples = kExamples;
  config.seed = 7;
  config.max_retries = 1;
  return config;
}

std::vector<std::string> Strings(const std::vector<Atom>& atoms) {
  std::vector<std::string> out;
  for (const Atom& a : atoms) out.push_back(a.ToString());
  return out;
}

class ProdgEndToEnd : public ::testing::TestWithParam<std::string> {};

TEST_P(ProdgEndToEnd, GroundsEveryProblemToItsGroundTruth) {
  const std::string provider = GetParam();
  Scene scene;
  FakeVlmServer server([&](const ReceivedRequest& r) { return Answer(&scene, r); });
  for (const char* domain_name : {"blocksworld", "cooking", "hanoi"}) {
    pddl::Domain domain = LoadDomain(ProdgDir(domain_name) + "/domain.pddl");
    Vocabulary vocabulary = domain.vocabulary();
    for (int n = 1; n <= 7; ++n) {
      std::string stem = absl::StrCat("problem", n);
      SCOPED_TRACE(absl::StrCat(provider, " ", domain_name, " ", stem));
      ProdgCase truth = LoadCase(domain, ProdgDir(domain_name), stem);
      {
        std::lock_guard<std::mutex> lock(scene.mu);
        scene.vocabulary = vocabulary;
        scene.truth = truth;
        scene.query_image = vlm::PrepareImage(truth.image, 768)->bytes;
        scene.provider = provider;
        scene.stages.clear();
      }
      VlmGrounderOptions options;
      options.exclude_problem = stem;
      options.retry_base_delay = absl::Milliseconds(1);
      auto grounder =
          MakeVlmGrounder(ConfigFor(provider, server.url(), domain_name), std::move(options));
      ASSERT_TRUE(grounder.ok()) << grounder.status();
      Observation observation;
      observation.image = truth.image;
      observation.mime_type = "image/jpeg";
      Deadline deadline = Deadline::In(absl::Seconds(30));
      auto state = (*grounder)->GroundState(vocabulary, observation, deadline);
      ASSERT_TRUE(state.ok()) << state.status();
      EXPECT_THAT(state->objects, UnorderedElementsAreArray(truth.objects));
      EXPECT_THAT(Strings(state->atoms), UnorderedElementsAreArray(Strings(truth.atoms)));
      EXPECT_TRUE(state->diagnostics.empty()) << state->diagnostics[0];
      EXPECT_EQ(state->usage.vlm_calls, 2);
      EXPECT_EQ(state->usage.prompt_tokens, 200);
      auto goal = (*grounder)->GroundGoal(vocabulary, state->objects, truth.instruction,
                                          observation, deadline);
      ASSERT_TRUE(goal.ok()) << goal.status();
      EXPECT_THAT(Strings(goal->literals), UnorderedElementsAreArray(Strings(truth.goal)));
      std::lock_guard<std::mutex> lock(scene.mu);
      EXPECT_EQ(scene.stages, (std::vector<std::string>{"objects", "atoms", "goal"}));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Providers, ProdgEndToEnd, ::testing::Values("openai", "gemini"));

TEST(VlmGrounderTest, RecordThenReplayGroundsWithoutHttp) {
  Scene scene;
  FakeVlmServer server([&](const ReceivedRequest& r) { return Answer(&scene, r); });
  pddl::Domain domain = LoadDomain(ProdgDir("blocksworld") + "/domain.pddl");
  ProdgCase truth = LoadCase(domain, ProdgDir("blocksworld"), "problem4");
  scene.vocabulary = domain.vocabulary();
  scene.truth = truth;
  scene.query_image = vlm::PrepareImage(truth.image, 768)->bytes;
  scene.provider = "openai";
  std::string dir = absl::StrCat(::testing::TempDir(), "/vlm_e2e_cache_", getpid());
  std::filesystem::remove_all(dir);
  Observation observation;
  observation.image = truth.image;
  std::vector<std::string> recorded;
  for (const char* mode : {"record", "replay"}) {
    VlmConfig config = ConfigFor("openai", server.url(), "blocksworld");
    config.cache_dir = dir;
    config.cache_mode = mode;
    if (std::string(mode) == "replay") config.api_key_file.clear();  // replay needs no key
    VlmGrounderOptions options;
    options.exclude_problem = "problem4";
    auto grounder = MakeVlmGrounder(config, std::move(options));
    ASSERT_TRUE(grounder.ok()) << grounder.status();
    int before = server.request_count();
    auto state = (*grounder)->GroundState(scene.vocabulary, observation, Deadline::Infinite());
    ASSERT_TRUE(state.ok()) << state.status();
    std::vector<std::string> atoms = Strings(state->atoms);
    if (std::string(mode) == "record") {
      EXPECT_EQ(server.request_count() - before, 2);
      EXPECT_EQ(state->usage.vlm_calls, 2);
      recorded = atoms;
    } else {
      EXPECT_EQ(server.request_count(), before);  // zero HTTP calls
      EXPECT_EQ(state->usage.vlm_calls, 0);
      EXPECT_EQ(state->usage.cache_hits, 2);
      EXPECT_EQ(atoms, recorded);
    }
  }
}

TEST(VlmGrounderTest, BadRepliesAndSettingsAreClearErrors) {
  pddl::Domain domain = LoadDomain(ProdgDir("blocksworld") + "/domain.pddl");
  Vocabulary vocabulary = domain.vocabulary();
  std::string content = "this is not JSON";
  FakeVlmServer server([&](const ReceivedRequest&) {
    json reply = {
        {"choices", json::array({{{"message", {{"role", "assistant"}, {"content", content}}},
                                  {"finish_reason", "stop"}}})}};
    return FakeResponse{200, {}, reply.dump()};
  });
  VlmConfig config = ConfigFor("openai", server.url(), "blocksworld");
  config.num_examples = 0;
  auto grounder = MakeVlmGrounder(config);
  ASSERT_TRUE(grounder.ok()) << grounder.status();
  Observation text_obs;
  text_obs.text = "Two blocks, a on b.";
  auto objects = (*grounder)->GroundObjects(vocabulary, text_obs, Deadline::Infinite());
  EXPECT_EQ(objects.status().code(), absl::StatusCode::kInternal);
  EXPECT_THAT(std::string(objects.status().message()), HasSubstr("not valid JSON"));
  // Bad items are dropped with diagnostics, the rest kept.
  content = R"({"objects":[{"name":"a","type":"block"},{"name":"a","type":"block"},)"
            R"({"name":"t","type":"table"}]})";
  objects = (*grounder)->GroundObjects(vocabulary, text_obs, Deadline::Infinite());
  ASSERT_TRUE(objects.ok()) << objects.status();
  EXPECT_EQ(objects->objects, (std::vector<Object>{{"a", "block"}}));
  EXPECT_EQ(objects->diagnostics.size(), 2u);
  Observation empty;
  EXPECT_EQ((*grounder)->GroundObjects(vocabulary, empty, Deadline::Infinite()).status().code(),
            absl::StatusCode::kInvalidArgument);
  Observation garbage;
  garbage.image = "not an image";
  EXPECT_EQ((*grounder)->GroundObjects(vocabulary, garbage, Deadline::Infinite()).status().code(),
            absl::StatusCode::kInvalidArgument);

  // Examples of another domain are refused.
  VlmConfig other = ConfigFor("openai", server.url(), "hanoi");
  auto mismatched = MakeVlmGrounder(other);
  ASSERT_TRUE(mismatched.ok()) << mismatched.status();
  EXPECT_EQ(
      (*mismatched)->GroundObjects(vocabulary, text_obs, Deadline::Infinite()).status().code(),
      absl::StatusCode::kFailedPrecondition);

  VlmConfig bad = config;
  bad.provider = "nope";
  EXPECT_EQ(MakeVlmGrounder(bad).status().code(), absl::StatusCode::kInvalidArgument);
  bad = config;
  bad.api_key_file.clear();
  bad.api_key_env = "SYMBOLIZER_E2E_NO_SUCH_KEY";
  bad.provider = "openai";
  bad.base_url = "https://api.openai.com/v1";  // a hosted endpoint without a key
  EXPECT_EQ(MakeVlmGrounder(bad).status().code(), absl::StatusCode::kFailedPrecondition);
  bad = config;
  bad.cache_mode = "replay";
  EXPECT_EQ(MakeVlmGrounder(bad).status().code(), absl::StatusCode::kInvalidArgument);
  bad = config;
  bad.examples_dir = "/nonexistent/examples";
  bad.num_examples = 3;
  EXPECT_EQ(MakeVlmGrounder(bad).status().code(), absl::StatusCode::kNotFound);
}

// A PNG of a signature, an IHDR declaring `width` x `height` and an IEND: a few bytes that
// claim as many pixels as one likes, with nothing to decode.
std::string PngDeclaring(uint32_t width, uint32_t height) {
  auto u32 = [](std::string& out, uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>(v >> shift));
  };
  auto chunk = [&](std::string& out, const std::string& type_and_data) {
    u32(out, static_cast<uint32_t>(type_and_data.size() - 4));
    out += type_and_data;
    u32(out, static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(type_and_data.data()),
                                         static_cast<uInt>(type_and_data.size()))));
  };
  std::string header = "IHDR";
  u32(header, width);
  u32(header, height);
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB
  std::string png("\x89PNG\r\n\x1a\n", 8);
  chunk(png, header);
  chunk(png, "IDAT");  // empty
  chunk(png, "IEND");
  return png;
}

TEST(VlmGrounderTest, ImagesDeclaringTooManyPixelsAreRefusedUndecoded) {
  // Before: a 74-byte PNG declaring 8192 x 8192 passed the 67 MP limit, cost 0.45 s and 196 MB
  // on every try, under one mutex all images shared.
  pddl::Domain domain = LoadDomain(ProdgDir("blocksworld") + "/domain.pddl");
  FakeVlmServer server([](const ReceivedRequest&) { return FakeResponse{500, {}, "unused"}; });
  VlmConfig config = ConfigFor("openai", server.url(), "blocksworld");
  config.num_examples = 0;
  auto grounder = MakeVlmGrounder(config);
  ASSERT_TRUE(grounder.ok()) << grounder.status();
  Observation bomb;
  bomb.image = PngDeclaring(8192, 8192);
  bomb.mime_type = "image/png";
  for (int i = 0; i < 2; ++i) {  // the second time from the memo of failed images
    auto objects = (*grounder)->GroundObjects(domain.vocabulary(), bomb, Deadline::Infinite());
    EXPECT_EQ(objects.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(objects.status().message()),
                HasSubstr("8192x8192 pixels is larger than the limit of 16777216 pixels"));
  }
  EXPECT_EQ(server.requests().size(), 0u);
  // The bound is the grounder's setting (--vlm_max_image_pixels).
  config.max_image_pixels = int64_t{1} << 30;
  auto generous = MakeVlmGrounder(config);
  ASSERT_TRUE(generous.ok()) << generous.status();
  Observation small;
  small.image = PngDeclaring(64, 64);
  small.mime_type = "image/png";
  auto objects = (*generous)->GroundObjects(domain.vocabulary(), small, Deadline::Infinite());
  EXPECT_EQ(objects.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(objects.status().message()), ::testing::Not(HasSubstr("limit")));
}

TEST(VlmGrounderTest, SuccessorPredictionIsTextOnly) {
  pddl::Domain domain = LoadDomain(ProdgDir("blocksworld") + "/domain.pddl");
  Vocabulary vocabulary = domain.vocabulary();
  FakeVlmServer server([&](const ReceivedRequest& r) {
    json body = json::parse(r.body, nullptr, false);
    EXPECT_EQ(body["response_format"]["json_schema"]["name"], "successor");
    std::string text = body["messages"].back()["content"][0]["text"];
    EXPECT_THAT(text, HasSubstr("Action: (pick-up a robot)"));
    EXPECT_THAT(text, HasSubstr("(ontable a)"));
    json answer = {{"holding", {{{"a0", "a"}}}}, {"handfull", {{{"a0", "robot"}}}}};
    json reply = {
        {"choices", json::array({{{"message", {{"role", "assistant"}, {"content", answer.dump()}}},
                                  {"finish_reason", "stop"}}})}};
    return FakeResponse{200, {}, reply.dump()};
  });
  VlmConfig config = ConfigFor("openai", server.url(), "blocksworld");
  config.num_examples = 0;
  auto grounder = MakeVlmGrounder(config);
  ASSERT_TRUE(grounder.ok());
  std::vector<Object> objects = {{"a", "block"}, {"robot", "robot"}};
  std::vector<Atom> atoms = {{"ontable", {"a"}}, {"clear", {"a"}}, {"handempty", {"robot"}}};
  auto next = (*grounder)->PredictSuccessor(
      vocabulary, objects, atoms, GroundAction{"pick-up", {"a", "robot"}}, Deadline::Infinite());
  ASSERT_TRUE(next.ok()) << next.status();
  EXPECT_THAT(Strings(next->atoms), UnorderedElementsAreArray({"(holding a)", "(handfull robot)"}));
  EXPECT_EQ((*grounder)
                ->PredictSuccessor(vocabulary, objects, atoms, GroundAction{"fly", {}},
                                   Deadline::Infinite())
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace symbolizer

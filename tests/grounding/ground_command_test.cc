// `symbolizer ground`: the command logic (RunGround / FormatGroundResult / flag spellings) and,
// when the CLI binary is built, the real binary run as a subprocess against the loopback VLM:
// ProDG images grounded through both wire formats, JSON output, exit code 2 with the reason on
// stderr on failures.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "core/grounding/vlm/reply_parser.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/grounding/grounding_test_util.h"
#include "tests/testing/fake_vlm_server.h"

#ifdef SYMBOLIZER_GROUND_COMMAND_LOGIC_ONLY
#include "client/cli/ground_command.h"
#include "tests/testing/test_files.h"
#endif

namespace symbolizer {
namespace {

using ::nlohmann::json;
using ::symbolizer::testing::FakeResponse;
using ::symbolizer::testing::FakeVlmServer;
using ::symbolizer::testing::LoadCase;
using ::symbolizer::testing::LoadDomain;
using ::symbolizer::testing::ProdgCase;
using ::symbolizer::testing::ProdgDir;
using ::symbolizer::testing::ReceivedRequest;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAreArray;

// A perfect VLM for one ProDG problem, speaking OpenAI or Gemini depending on the path.
class TruthVlm {
 public:
  TruthVlm(Vocabulary vocabulary, ProdgCase truth)
      : vocabulary_(std::move(vocabulary)), truth_(std::move(truth)) {}

  FakeResponse operator()(const ReceivedRequest& r) const {
    bool gemini = r.path.find(":generateContent") != std::string::npos;
    json body = json::parse(r.body, nullptr, false);
    json schema = gemini ? body["generationConfig"]["responseJsonSchema"]
                         : body["response_format"]["json_schema"]["schema"];
    json answer;
    if (schema["properties"].contains("objects")) {
      answer = vlm::ObjectsAnswer(truth_.objects);
    } else {
      bool goal = false;
      std::vector<std::string> predicates;
      for (const auto& [name, node] : schema["properties"].items()) {
        predicates.push_back(name);
        if (node.contains("items") && node["items"]["properties"].contains("negated")) goal = true;
      }
      answer = vlm::AtomsAnswer(vocabulary_, predicates, goal ? truth_.goal : truth_.atoms, goal);
    }
    std::string text = answer.dump();
    if (gemini) {
      json reply = {
          {"candidates", json::array({{{"content", {{"parts", json::array({{{"text", text}}})}}},
                                       {"finishReason", "STOP"}}})}};
      return FakeResponse{200, {}, reply.dump()};
    }
    json reply = {{"choices", json::array({{{"message", {{"role", "assistant"}, {"content", text}}},
                                            {"finish_reason", "stop"}}})},
                  {"usage", {{"prompt_tokens", 50}, {"completion_tokens", 5}}}};
    return FakeResponse{200, {}, reply.dump()};
  }

 private:
  Vocabulary vocabulary_;
  ProdgCase truth_;
};

std::vector<std::string> Strings(const std::vector<Atom>& atoms) {
  std::vector<std::string> out;
  for (const Atom& a : atoms) out.push_back(a.ToString());
  return out;
}

#ifdef SYMBOLIZER_GROUND_COMMAND_LOGIC_ONLY

TEST(GroundCommandTest, FlagSpellings) {
  EXPECT_EQ(cli::CanonicalGroundArgs({"ground", "--num-examples=3", "--base-url", "http://a-b/v1",
                                      "--image", "x-y.jpg", "--domain=d-e.pddl", "--", "--model"}),
            (std::vector<std::string>{"ground", "--vlm_num_examples=3", "--vlm_base_url",
                                      "http://a-b/v1", "--ground_image", "x-y.jpg",
                                      "--domain=d-e.pddl", "--", "--model"}));
}

TEST(GroundCommandTest, GroundsAProdgImageAndFormatsJson) {
  pddl::Domain domain = LoadDomain(ProdgDir("cooking") + "/domain.pddl");
  ProdgCase truth = LoadCase(domain, ProdgDir("cooking"), "problem5");
  FakeVlmServer server(TruthVlm(domain.vocabulary(), truth));
  std::string key = absl::StrCat(::testing::TempDir(), "/ground_cmd_key_", getpid());
  std::ofstream(key) << "k";
  cli::GroundRequest request;
  request.domain_path = ProdgDir("cooking") + "/domain.pddl";
  request.image_path = ProdgDir("cooking") + "/observations/problem5.jpg";
  request.instruction = truth.instruction;
  request.vlm.provider = "openai";
  request.vlm.base_url = server.url() + "/v1";
  request.vlm.model = "m";
  request.vlm.api_key_file = key;
  request.vlm.examples_dir = ProdgDir("cooking");
  request.vlm.num_examples = 3;
  auto result = cli::RunGround(request, Deadline::In(absl::Seconds(30)));
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_THAT(result->objects, UnorderedElementsAreArray(truth.objects));
  EXPECT_THAT(Strings(result->atoms), UnorderedElementsAreArray(Strings(truth.atoms)));
  EXPECT_THAT(Strings(result->goal), UnorderedElementsAreArray(Strings(truth.goal)));
  EXPECT_EQ(result->usage.vlm_calls, 3);
  json out = json::parse(cli::FormatGroundResult(*result, "json"), nullptr, false);
  ASSERT_FALSE(out.is_discarded());
  EXPECT_EQ(out["objects"].size(), truth.objects.size());
  EXPECT_EQ(out["objects"][0]["name"], result->objects[0].name);
  EXPECT_EQ(out["atoms"].size(), truth.atoms.size());
  EXPECT_EQ(out["goal"].get<std::vector<std::string>>(), Strings(result->goal));
  // The query's own problem was never an example: 3 examples from the other 6 problems.
  for (const ReceivedRequest& r : server.requests()) {
    json body = json::parse(r.body, nullptr, false);
    EXPECT_EQ(body["messages"].size(), 1u + 2 * 3 + 1);
  }
  std::string text = cli::FormatGroundResult(*result, "text");
  EXPECT_THAT(text, HasSubstr("objects: "));
  EXPECT_THAT(text, HasSubstr("(is-sliced"));
}

TEST(GroundCommandTest, BadRequestsAreErrors) {
  cli::GroundRequest request;
  EXPECT_EQ(cli::RunGround(request, Deadline::Infinite()).status().code(),
            absl::StatusCode::kInvalidArgument);
  request.domain_path = ProdgDir("hanoi") + "/domain.pddl";
  EXPECT_EQ(cli::RunGround(request, Deadline::Infinite()).status().code(),
            absl::StatusCode::kInvalidArgument);  // neither image nor text
  request.image_path = "/nonexistent.jpg";
  EXPECT_EQ(cli::RunGround(request, Deadline::Infinite()).status().code(),
            absl::StatusCode::kNotFound);
}

#endif  // SYMBOLIZER_GROUND_COMMAND_LOGIC_ONLY

#ifdef SYMBOLIZER_CLI_PATH

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

RunResult RunCli(const std::string& args) {
  std::string err_path = absl::StrCat(::testing::TempDir(), "/ground_cli_err_", getpid());
  std::string command = absl::StrCat(SYMBOLIZER_CLI_PATH, " ground ", args, " 2>", err_path);
  RunResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) result.out.append(buffer, n);
  int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = ReadTestFile(err_path);
  return result;
}

class GroundCliTest : public ::testing::TestWithParam<std::string> {};

TEST_P(GroundCliTest, GroundsProdgImagesEndToEnd) {
  const std::string provider = GetParam();
  setenv(provider == "gemini" ? "GEMINI_API_KEY" : "OPENAI_API_KEY", "cli-test-key", 1);
  for (const char* name : {"blocksworld", "hanoi"}) {
    pddl::Domain domain = LoadDomain(ProdgDir(name) + "/domain.pddl");
    ProdgCase truth = LoadCase(domain, ProdgDir(name), "problem3");
    FakeVlmServer server(TruthVlm(domain.vocabulary(), truth));
    std::string base = provider == "gemini" ? server.url() : server.url() + "/v1";
    RunResult run =
        RunCli(absl::StrCat("--domain ", ProdgDir(name), "/domain.pddl --image ", ProdgDir(name),
                            "/observations/problem3.jpg --instruction '", truth.instruction,
                            "' --examples ", ProdgDir(name), " --num-examples 2 --provider ",
                            provider, " --base-url ", base, " --model fake --format json"));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    json out = json::parse(run.out, nullptr, false);
    ASSERT_FALSE(out.is_discarded()) << run.out;
    std::vector<Object> objects;
    for (const json& o : out["objects"]) objects.push_back({o["name"], o["type"]});
    EXPECT_THAT(objects, UnorderedElementsAreArray(truth.objects));
    EXPECT_THAT(out["atoms"].get<std::vector<std::string>>(),
                UnorderedElementsAreArray(Strings(truth.atoms)));
    EXPECT_THAT(out["goal"].get<std::vector<std::string>>(),
                UnorderedElementsAreArray(Strings(truth.goal)));
    EXPECT_EQ(server.request_count(), 3);
    for (const ReceivedRequest& r : server.requests()) {
      EXPECT_EQ(provider == "gemini" ? r.Header("x-goog-api-key") : r.Header("authorization"),
                provider == "gemini" ? "cli-test-key" : "Bearer cli-test-key");
    }
    EXPECT_THAT(run.err, ::testing::Not(HasSubstr("cli-test-key")));
  }
}

INSTANTIATE_TEST_SUITE_P(Providers, GroundCliTest, ::testing::Values("openai", "gemini"));

TEST(GroundCliFailureTest, ExitsTwoWithTheReason) {
  setenv("OPENAI_API_KEY", "cli-test-key", 1);
  FakeVlmServer server([](const ReceivedRequest&) {
    return FakeResponse{401, {}, R"({"error":{"message":"Incorrect API key provided"}})"};
  });
  std::string common =
      absl::StrCat("--domain ", ProdgDir("hanoi"), "/domain.pddl --image ", ProdgDir("hanoi"),
                   "/observations/problem1.jpg --provider openai", " --model fake --base-url ",
                   server.url(), "/v1");
  RunResult denied = RunCli(common);
  EXPECT_EQ(denied.exit_code, 2);
  EXPECT_THAT(denied.err, HasSubstr("UNAUTHENTICATED"));
  EXPECT_THAT(denied.err, HasSubstr("Incorrect API key"));
  RunResult unknown = RunCli(common + " --no-such-flag 1");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown flag"));
  RunResult no_image = RunCli(absl::StrCat("--domain ", ProdgDir("hanoi"), "/domain.pddl"));
  EXPECT_EQ(no_image.exit_code, 2);
  EXPECT_THAT(no_image.err, HasSubstr("--image"));
  RunResult bad_domain = RunCli("--domain /nonexistent.pddl --image x.jpg --model m --base-url u");
  EXPECT_EQ(bad_domain.exit_code, 2);
  EXPECT_THAT(bad_domain.err, HasSubstr("/nonexistent.pddl"));
}

// `symbolizer eval grounding` through the main CLI, the VLM on Gemini's wire format: a folder in
// ProDG layout whose first problem is the query and whose other problem is the only possible
// in-context example.
TEST(EvalGroundingCliTest, ScoresAVlmOverGeminiPerDomain) {
  setenv("GEMINI_API_KEY", "cli-test-key", 1);
  const std::string src = ProdgDir("blocksworld");
  pddl::Domain domain = LoadDomain(src + "/domain.pddl");
  ProdgCase truth = LoadCase(domain, src, "problem3");
  const std::string dir =
      absl::StrCat(::testing::TempDir(), "/eval_grounding_cli_", getpid(), "/blocksworld");
  std::filesystem::create_directories(dir + "/problems");
  std::filesystem::create_directories(dir + "/observations");
  std::filesystem::create_directories(dir + "/instructions");
  std::filesystem::copy_file(src + "/domain.pddl", dir + "/domain.pddl");
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"problem3", "problem3"}, {"problem5", "problem7"}}) {
    std::filesystem::copy_file(src + "/problems/" + from + ".pddl",
                               dir + "/problems/" + to + ".pddl");
    std::filesystem::copy_file(src + "/observations/" + from + ".jpg",
                               dir + "/observations/" + to + ".jpg");
    std::filesystem::copy_file(src + "/instructions/" + from + ".txt",
                               dir + "/instructions/" + to + ".txt");
  }
  FakeVlmServer server(TruthVlm(domain.vocabulary(), truth));
  std::string command =
      absl::StrCat(SYMBOLIZER_CLI_PATH, " eval grounding --data ", dir,
                   " --instances 1 --grounding vlm", " --provider gemini --base-url ", server.url(),
                   " --model fake --num-examples 1", " --format json 2>/dev/null");
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;
  json j = json::parse(out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << out;
  ASSERT_EQ(j["domains"].size(), 2u);  // blocksworld and all
  for (const char* part : {"objects", "atoms", "goal"}) {
    EXPECT_DOUBLE_EQ(j["domains"][0]["strict"][part]["f1"].get<double>(), 1.0) << part;
  }
  EXPECT_EQ(server.request_count(), 3);
  // The one example is problem7's image, never the query's own.
  const std::string query_image = absl::Base64Escape(truth.image);
  for (const ReceivedRequest& r : server.requests()) {
    EXPECT_NE(r.path.find(":generateContent"), std::string::npos);
    json body = json::parse(r.body, nullptr, false);
    const json& contents = body["contents"];
    for (size_t i = 0; i + 1 < contents.size(); ++i) {
      for (const json& p : contents[i]["parts"]) {
        if (p.contains("inline_data")) {
          EXPECT_NE(p["inline_data"]["data"], query_image);
        }
      }
    }
  }
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
}

#endif  // SYMBOLIZER_CLI_PATH

}  // namespace
}  // namespace symbolizer

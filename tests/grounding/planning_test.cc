// The planning baselines' VLM requests: plan schemas in their three forms and the fallback when
// the task's ground actions do not fit a dialect's limits, plan and score reply parsing, and
// both requests over real HTTP in the OpenAI and Gemini wire formats (the server checks the
// schema, the image, the goal and the actions in the prompt). Also MakeVlmClient's checks.
#include "core/grounding/vlm/planning.h"

#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "core/grounding/vlm/schema.h"
#include "core/grounding/vlm/vlm_client.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/grounding/grounding_test_util.h"
#include "tests/testing/fake_vlm_server.h"
#include "tests/testing/test_files.h"

namespace symbolizer::vlm {
namespace {

using ::symbolizer::testing::FakeResponse;
using ::symbolizer::testing::FakeVlmServer;
using ::symbolizer::testing::ReceivedRequest;
using ::testing::HasSubstr;

Vocabulary Blocks() {
  return ::symbolizer::testing::LoadDomain(::symbolizer::testing::ProdgDir("blocksworld") +
                                           "/domain.pddl")
      .vocabulary();
}

std::vector<Object> BlockObjects(int n) {
  std::vector<Object> out;
  for (int i = 0; i < n; ++i) out.push_back(Object{absl::StrCat("b", i), "block"});
  out.push_back(Object{"robot", "robot"});
  return out;
}

// Every (stack x y) / (unstack x y) / (pickup x) / (putdown x) over n blocks, with the robot.
std::vector<GroundAction> BlockActions(const Vocabulary& v, int n) {
  std::vector<GroundAction> out;
  for (const ActionDef& a : v.actions) {
    for (int i = 0; i < n; ++i) {
      if (a.params.size() == 2) {
        out.push_back(GroundAction{a.name, {absl::StrCat("b", i), "robot"}});
        continue;
      }
      for (int j = 0; j < n; ++j) {
        if (i != j)
          out.push_back(
              GroundAction{a.name, {absl::StrCat("b", i), absl::StrCat("b", j), "robot"}});
      }
    }
  }
  return out;
}

std::string OpenAiReply(const std::string& content) {
  return json{{"choices", json::array({{{"message", {{"role", "assistant"}, {"content", content}}},
                                        {"finish_reason", "stop"}}})},
              {"usage", {{"prompt_tokens", 10}, {"completion_tokens", 4}}}}
      .dump();
}

std::string GeminiReply(const std::string& text) {
  return json{
      {"candidates", json::array({{{"content", {{"parts", json::array({{{"text", text}}})}}},
                                   {"finishReason", "STOP"}}})}}
      .dump();
}

std::string KeyFile() {
  std::string path = absl::StrCat(::testing::TempDir(), "/planning_test_key_", getpid());
  std::ofstream(path) << "sk-plan";
  return path;
}

VlmConfig Config(const std::string& provider, const std::string& url) {
  VlmConfig c;
  c.provider = provider;
  c.base_url = url;
  c.model = "m1";
  c.api_key_file = KeyFile();
  c.max_retries = 0;
  return c;
}

TEST(PlanSchemaTest, SmallTasksEnumerateGroundActionsLargeOnesFallBack) {
  Vocabulary v = Blocks();
  std::vector<Object> objects = BlockObjects(4);
  std::vector<GroundAction> actions = BlockActions(v, 4);
  ASSERT_FALSE(actions.empty());
  EXPECT_EQ(ChoosePlanForm(v, objects, actions, Dialect::kOpenAiStrict), PlanForm::kGroundActions);
  json schema = PlanSchema(v, objects, actions, Dialect::kOpenAiStrict, PlanForm::kGroundActions);
  const json& items = schema["properties"]["plan"]["items"];
  EXPECT_EQ(items["enum"].size(), actions.size());
  EXPECT_EQ(items["enum"][0], actions[0].ToString());
  EXPECT_EQ(schema["additionalProperties"], false);

  // 12 blocks: 2 * 12 + 2 * 132 = 288 ground actions, beyond Gemini's 90 per enum, within
  // OpenAI's; the lifted form (4 action names, 13 object names) fits Gemini.
  std::vector<Object> many = BlockObjects(12);
  std::vector<GroundAction> more = BlockActions(v, 12);
  EXPECT_EQ(ChoosePlanForm(v, many, more, Dialect::kOpenAiStrict), PlanForm::kGroundActions);
  EXPECT_EQ(ChoosePlanForm(v, many, more, Dialect::kGeminiJson), PlanForm::kLiftedActions);
  json lifted = PlanSchema(v, many, more, Dialect::kGeminiOpenApi, PlanForm::kLiftedActions);
  const json& item = lifted["properties"]["plan"]["items"];
  EXPECT_EQ(item["type"], "OBJECT");
  EXPECT_EQ(item["properties"]["name"]["enum"].size(), v.actions.size());
  EXPECT_EQ(item["properties"]["args"]["items"]["enum"].size(), many.size());
  // 120 objects: even the object enum is past Gemini's limit; free strings remain.
  EXPECT_EQ(ChoosePlanForm(v, BlockObjects(120), BlockActions(v, 12), Dialect::kGeminiJson),
            PlanForm::kFreeText);
  EXPECT_EQ(StateScoreSchema(Dialect::kGeminiOpenApi)["properties"]["steps_to_goal"]["type"],
            "INTEGER");
}

TEST(PlanReplyTest, ParsesEveryFormAndRejectsMalformedReplies) {
  auto plan = ParsePlanReply(
      R"j({"plan": ["(Unstack b1 b0 robot)", {"name": "putdown", "args": ["b1", "robot"]}, "pickup b0 robot"]})j");
  ASSERT_TRUE(plan.ok()) << plan.status();
  ASSERT_EQ(plan->size(), 3u);
  EXPECT_EQ((*plan)[0], (GroundAction{"unstack", {"b1", "b0", "robot"}}));
  EXPECT_EQ((*plan)[1], (GroundAction{"putdown", {"b1", "robot"}}));
  EXPECT_EQ((*plan)[2], (GroundAction{"pickup", {"b0", "robot"}}));
  auto empty = ParsePlanReply("```json\n{\"plan\": []}\n```");
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());
  EXPECT_EQ(ParsePlanReply("stack b1 b0").status().code(), absl::StatusCode::kInternal);
  EXPECT_EQ(ParsePlanReply(R"({"actions": []})").status().code(), absl::StatusCode::kInternal);
  EXPECT_THAT(ParsePlanReply(R"({"plan": [3]})").status().message(), HasSubstr("item 1"));

  EXPECT_EQ(*ParseStateScoreReply(R"({"steps_to_goal": 4})"), 4);
  EXPECT_EQ(*ParseStateScoreReply(R"({"steps_to_goal": 2.6})"), 3);
  EXPECT_EQ(*ParseStateScoreReply(R"({"steps_to_goal": -2})"), 0);
  EXPECT_EQ(ParseStateScoreReply(R"({"steps": 4})").status().code(), absl::StatusCode::kInternal);
  EXPECT_EQ(ParseStateScoreReply(R"({"steps_to_goal": "four"})").status().code(),
            absl::StatusCode::kInternal);
}

TEST(PlanWireTest, OpenAiAndGeminiRequestsCarryImageGoalActionsAndTheEnum) {
  Vocabulary v = Blocks();
  std::vector<Object> objects = BlockObjects(3);
  std::vector<GroundAction> actions = BlockActions(v, 3);
  const std::string image =
      ReadTestFile(::symbolizer::testing::ProdgDir("blocksworld") + "/observations/problem1.jpg");
  Observation scene;
  scene.image = image;
  scene.mime_type = "image/jpeg";
  const std::string goal = "Stack b0 on b1.";
  const std::string answer = R"j({"plan": ["(pick-up b0 robot)", "(stack b0 b1 robot)"]})j";
  for (const std::string provider : {"openai", "gemini"}) {
    const bool gemini = provider == "gemini";
    FakeVlmServer server([&](const ReceivedRequest& r) {
      json body = json::parse(r.body, nullptr, false);
      std::string text = r.body;
      json schema = gemini ? body["generationConfig"]["responseJsonSchema"]
                           : body["response_format"]["json_schema"]["schema"];
      const json& items = schema["properties"]["plan"]["items"];
      // The enum of ground actions, the image bytes, the goal and the lifted actions.
      bool ok = items["enum"].size() == actions.size() &&
                text.find(absl::Base64Escape(image)) != std::string::npos &&
                text.find(goal) != std::string::npos &&
                text.find("(stack ?x - block ?y - block ?robot - robot)") != std::string::npos;
      if (gemini) {
        ok = ok && r.path == "/v1beta/models/m1:generateContent" &&
             r.Header("x-goog-api-key") == "sk-plan" &&
             body["contents"][0]["parts"][1]["inline_data"]["mime_type"] == "image/jpeg";
      } else {
        ok = ok && r.path == "/v1/chat/completions" &&
             r.Header("authorization") == "Bearer sk-plan" &&
             body["response_format"]["json_schema"]["name"] == "plan" &&
             body["messages"][1]["content"][1]["image_url"]["url"].get<std::string>().rfind(
                 "data:image/jpeg;base64,", 0) == 0;
      }
      if (!ok) return FakeResponse{400, {}, R"({"error":{"message":"request check failed"}})"};
      return FakeResponse{200, {}, gemini ? GeminiReply(answer) : OpenAiReply(answer)};
    });
    auto client = MakeVlmClient(Config(provider, gemini ? server.url() : server.url() + "/v1"));
    ASSERT_TRUE(client.ok()) << client.status();
    PlanQuery query{v, objects, actions, scene, goal};
    auto reply = RequestPlan(**client, query, Deadline::In(absl::Seconds(20)));
    ASSERT_TRUE(reply.ok()) << provider << ": " << reply.status();
    EXPECT_EQ(reply->form, PlanForm::kGroundActions);
    ASSERT_EQ(reply->plan.size(), 2u);
    EXPECT_EQ(reply->plan[1], (GroundAction{"stack", {"b0", "b1", "robot"}}));
    EXPECT_EQ(reply->usage.vlm_calls, 1);
    EXPECT_EQ(server.request_count(), 1);
  }
}

TEST(ScoreWireTest, StateScoringSendsTheStateAndGoalAndReadsTheEstimate) {
  Vocabulary v = Blocks();
  std::vector<Object> objects = BlockObjects(2);
  std::vector<Atom> state = {Atom{"on", {"b0", "b1"}}, Atom{"clear", {"b0"}}};
  const std::string goal = "(on b1 b0)";
  FakeVlmServer server([&](const ReceivedRequest& r) {
    json body = json::parse(r.body, nullptr, false);
    const std::string prompt = body["contents"][0]["parts"][0]["text"];
    json schema = body["generationConfig"]["responseJsonSchema"];
    if (prompt.find("State: (on b0 b1) (clear b0)") == std::string::npos ||
        prompt.find("Goal: (on b1 b0)") == std::string::npos ||
        schema["properties"]["steps_to_goal"]["type"] != "integer") {
      return FakeResponse{400, {}, R"({"error":{"message":"request check failed"}})"};
    }
    return FakeResponse{200, {}, GeminiReply(R"({"steps_to_goal": 4})")};
  });
  auto client = MakeVlmClient(Config("gemini", server.url()));
  ASSERT_TRUE(client.ok()) << client.status();
  StateScoreQuery query{v, objects, state, goal};
  auto score = RequestStateScore(**client, query, Deadline::In(absl::Seconds(20)));
  ASSERT_TRUE(score.ok()) << score.status();
  EXPECT_EQ(score->steps_to_goal, 4);
  server.set_handler([](const ReceivedRequest&) {
    return FakeResponse{200, {}, GeminiReply("four steps, I think")};
  });
  auto bad = RequestStateScore(**client, query, Deadline::In(absl::Seconds(20)));
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInternal);
  EXPECT_THAT(bad.status().message(), HasSubstr("not valid JSON"));
}

TEST(MakeVlmClientTest, RejectsBadSettings) {
  VlmConfig c = Config("openai", "http://127.0.0.1:9/v1");
  EXPECT_TRUE(MakeVlmClient(c).ok());
  VlmConfig no_model = c;
  no_model.model.clear();
  EXPECT_EQ(MakeVlmClient(no_model).status().code(), absl::StatusCode::kInvalidArgument);
  VlmConfig bad_provider = c;
  bad_provider.provider = "nope";
  EXPECT_EQ(MakeVlmClient(bad_provider).status().code(), absl::StatusCode::kInvalidArgument);
  VlmConfig no_cache_dir = c;
  no_cache_dir.cache_mode = "record";
  EXPECT_EQ(MakeVlmClient(no_cache_dir).status().code(), absl::StatusCode::kInvalidArgument);
  VlmConfig no_key = c;
  no_key.api_key_file.clear();
  no_key.api_key_env = "SYMBOLIZER_TEST_SURELY_UNSET_KEY";
  EXPECT_TRUE(MakeVlmClient(no_key).ok());  // a local server needs no key
  no_key.provider = "openai";
  no_key.base_url = "https://api.openai.com/v1";  // the hosted endpoint does
  EXPECT_EQ(MakeVlmClient(no_key).status().code(), absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace symbolizer::vlm

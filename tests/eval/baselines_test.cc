// The Table 5 baselines through a real HTTP VLM fake that checks every request (OpenAI and
// Gemini wire formats): direct VLM planning succeeds with a correct plan, an invalid plan is a
// counted failure (not an error), a malformed reply is the instance's clear error; the VLM
// heuristic inside gbfs-custom finds a plan with a fake that scores states by their unsatisfied
// goal atoms. Also the report's baseline rows.
#include "client/eval/baselines.h"

#include <unistd.h>

#include <fstream>
#include <mutex>
#include <regex>
#include <set>

#include "absl/strings/str_cat.h"
#include "client/eval/replay.h"
#include "client/eval/report.h"
#include "core/grounding/grounder_factory.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "sim/simulator.h"
#include "tests/testing/fake_vlm_server.h"

namespace symbolizer::eval {
namespace {

using ::nlohmann::json;
using ::symbolizer::testing::FakeResponse;
using ::symbolizer::testing::FakeVlmServer;
using ::symbolizer::testing::ReceivedRequest;
using ::testing::HasSubstr;

bool IsGemini(const ReceivedRequest& r) {
  return r.path.find(":generateContent") != std::string::npos;
}

FakeResponse Reply(const ReceivedRequest& r, const std::string& text) {
  if (IsGemini(r)) {
    json reply = {
        {"candidates", json::array({{{"content", {{"parts", json::array({{{"text", text}}})}}},
                                     {"finishReason", "STOP"}}})}};
    return FakeResponse{200, {}, reply.dump()};
  }
  json reply = {{"choices", json::array({{{"message", {{"role", "assistant"}, {"content", text}}},
                                          {"finish_reason", "stop"}}})}};
  return FakeResponse{200, {}, reply.dump()};
}

FakeResponse Reject(const std::string& why) {
  return FakeResponse{400, {}, json{{"error", {{"message", why}}}}.dump()};
}

// The query's text and whether it carries a PNG image, in either wire format.
struct Query {
  std::string text;
  bool png = false;
  json schema;
};
Query ReadQuery(const ReceivedRequest& r) {
  json body = json::parse(r.body, nullptr, false);
  Query q;
  if (IsGemini(r)) {
    q.schema = body["generationConfig"]["responseJsonSchema"];
    for (const json& p : body["contents"].back()["parts"]) {
      if (p.contains("text")) q.text += p["text"].get<std::string>();
      if (p.contains("inline_data")) q.png |= p["inline_data"]["mime_type"] == "image/png";
    }
  } else {
    q.schema = body["response_format"]["json_schema"]["schema"];
    for (const json& p : body["messages"].back()["content"]) {
      if (p["type"] == "text") q.text += p["text"].get<std::string>();
      if (p["type"] == "image_url") {
        q.png |= p["image_url"]["url"].get<std::string>().rfind("data:image/png;base64,", 0) == 0;
      }
    }
  }
  return q;
}

// "(on a b) (clear a)" after `label` up to the end of its line.
std::set<std::string> AtomsAfter(const std::string& text, const std::string& label) {
  std::set<std::string> out;
  size_t at = text.find(label);
  if (at == std::string::npos) return out;
  const std::string line = text.substr(at + label.size(), text.find('\n', at) - at - label.size());
  static const std::regex atom(R"re(\([^()]*\))re");
  for (std::sregex_iterator it(line.begin(), line.end(), atom), end; it != end; ++it)
    out.insert(it->str());
  return out;
}

class BaselinesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::RegisterBuiltinWorlds(registry_);
    simulator_ = std::make_unique<sim::Simulator>(registry_);
    SuiteOptions options;
    options.data_dir = std::string(SYMBOLIZER_SHARED_DIR) + "/data";
    options.max_instances = 2;
    absl::StatusOr<std::vector<Instance>> suite = BuildSuite("viplan-blocks", options, registry_);
    ASSERT_TRUE(suite.ok()) << suite.status();
    instances_ = *suite;
    ASSERT_EQ(instances_.size(), 2u);
    key_file_ = absl::StrCat(::testing::TempDir(), "/baselines_test_key_", getpid());
    std::ofstream(key_file_) << "sk-baseline";
    config_.budget.max_expansions = 100000;
    config_.instance_deadline_seconds = 60;
  }

  std::unique_ptr<vlm::VlmClient> Client(const FakeVlmServer& server, const std::string& provider) {
    VlmConfig c;
    c.provider = provider;
    c.base_url = provider == "gemini" ? server.url() : server.url() + "/v1";
    c.model = "m";
    c.api_key_file = key_file_;
    c.max_retries = 0;
    auto client = vlm::MakeVlmClient(c);
    EXPECT_TRUE(client.ok()) << client.status();
    return std::move(client).value();
  }

  // A plan of the true task, found by A*, as the strings the schema enumerates.
  std::vector<std::string> TruePlan(const Instance& instance) {
    SearchControl control;
    absl::StatusOr<SearchRun> run = SearchTask(*simulator_, instance.spec, "astar", {}, control);
    EXPECT_TRUE(run.ok() && run->outcome == SearchOutcome::kSolved);
    std::vector<std::string> plan;
    if (run.ok()) {
      for (const GroundAction& a : run->plan) plan.push_back(a.ToString());
    }
    return plan;
  }

  sim::WorldRegistry registry_;
  std::unique_ptr<sim::Simulator> simulator_;
  std::vector<Instance> instances_;
  std::string key_file_;
  RunConfig config_;
};

TEST_F(BaselinesTest, DirectPlanningSucceedsWithACorrectPlanInBothWireFormats) {
  for (const std::string provider : {"openai", "gemini"}) {
    for (const Instance& instance : instances_) {
      const std::vector<std::string> plan = TruePlan(instance);
      ASSERT_FALSE(plan.empty());
      FakeVlmServer server([&](const ReceivedRequest& r) {
        Query q = ReadQuery(r);
        if (!q.png) return Reject("no PNG image of the scene");
        const json& items = q.schema["properties"]["plan"]["items"];
        for (const std::string& step : plan) {
          if (std::find(items["enum"].begin(), items["enum"].end(), step) == items["enum"].end()) {
            return Reject(absl::StrCat("the enum lacks ", step));
          }
        }
        if (q.text.find("Goal: (") == std::string::npos ||
            q.text.find("Actions:\n(") == std::string::npos) {
          return Reject("no goal literals or actions in the prompt");
        }
        return Reply(r, json{{"plan", plan}}.dump());
      });
      std::unique_ptr<vlm::VlmClient> client = Client(server, provider);
      InstanceResult r = RunVlmPlanInstance(instance, *client, *simulator_, config_);
      EXPECT_TRUE(r.success) << provider << " " << instance.name << ": " << r.error << r.failure;
      EXPECT_TRUE(r.error.empty()) << r.error;
      EXPECT_EQ(r.method, "vlm-plan");
      EXPECT_EQ(r.plan_length, static_cast<int>(plan.size()));
      EXPECT_EQ(r.usage.vlm_calls, 1);
      EXPECT_EQ(server.request_count(), 1);
    }
  }
}

TEST_F(BaselinesTest, AnInvalidPlanIsACountedFailureAndAMalformedReplyAnError) {
  const Instance& instance = instances_[0];
  std::vector<std::string> plan = TruePlan(instance);
  ASSERT_GE(plan.size(), 2u);
  std::string answer;
  FakeVlmServer server([&](const ReceivedRequest& r) {
    if (answer == "500") return FakeResponse{500, {}, R"({"error":{"message":"overloaded"}})"};
    return Reply(r, answer);
  });
  std::unique_ptr<vlm::VlmClient> client = Client(server, "openai");
  std::vector<InstanceResult> results;

  // The last step first: the true goal is not reached.
  std::vector<std::string> shuffled = {plan.back()};
  shuffled.insert(shuffled.end(), plan.begin(), plan.end() - 1);
  answer = json{{"plan", shuffled}}.dump();
  results.push_back(RunVlmPlanInstance(instance, *client, *simulator_, config_));
  EXPECT_FALSE(results.back().success);
  EXPECT_TRUE(results.back().error.empty()) << results.back().error;
  EXPECT_FALSE(results.back().failure.empty());

  // Stops short: every step applies, the true goal does not hold.
  answer = json{{"plan", std::vector<std::string>(plan.begin(), plan.end() - 1)}}.dump();
  results.push_back(RunVlmPlanInstance(instance, *client, *simulator_, config_));
  EXPECT_FALSE(results.back().success);
  EXPECT_TRUE(results.back().error.empty());
  EXPECT_THAT(results.back().failure, HasSubstr("goal literal"));

  // An action the task does not have (a server without constrained decoding could send it).
  answer = R"j({"plan": ["(teleport everything)"]})j";
  results.push_back(RunVlmPlanInstance(instance, *client, *simulator_, config_));
  EXPECT_FALSE(results.back().success);
  EXPECT_THAT(results.back().failure, HasSubstr("not an action of the true task"));

  // Not JSON: the instance's error, naming why.
  answer = "Sure! First pick up the red block, then ...";
  results.push_back(RunVlmPlanInstance(instance, *client, *simulator_, config_));
  EXPECT_FALSE(results.back().success);
  EXPECT_THAT(results.back().error, HasSubstr("INTERNAL"));
  EXPECT_THAT(results.back().error, HasSubstr("not valid JSON"));

  // A server error (no retries configured): the instance's error, and the call still counts.
  answer = "500";
  results.push_back(RunVlmPlanInstance(instance, *client, *simulator_, config_));
  EXPECT_THAT(results.back().error, HasSubstr("UNAVAILABLE"));
  EXPECT_EQ(results.back().usage.vlm_calls, 1);

  const std::vector<Summary> s = Summarize(results, SuiteKey);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].instances, 5);
  EXPECT_EQ(s[0].successes, 0);
  EXPECT_EQ(s[0].errors, 2);
  EXPECT_EQ(s[0].vlm_calls, 5);
  EXPECT_EQ(server.request_count(), 5);

  RunInfo info;
  info.command = "test";
  const std::string md = PlanningMarkdown(results, info);
  EXPECT_THAT(md, HasSubstr("| viplan-blocks / vlm-plan | 5 | 0.00 (0/5) | n/a |"));
  EXPECT_THAT(md, HasSubstr("[vlm-plan]"));
}

TEST_F(BaselinesTest, VlmHeuristicFindsThePlanWithAScoringFake) {
  for (const std::string provider : {"openai", "gemini"}) {
    std::mutex mu;
    int scored = 0;
    FakeVlmServer server([&](const ReceivedRequest& r) {
      Query q = ReadQuery(r);
      if (!q.schema["properties"].contains("steps_to_goal")) return Reject("not a scoring request");
      std::set<std::string> state = AtomsAfter(q.text, "State: ");
      std::set<std::string> goal = AtomsAfter(q.text, "Goal: ");
      if (state.empty() || goal.empty()) return Reject("no state or goal in the prompt");
      int missing = 0;
      for (const std::string& g : goal) missing += state.count(g) == 0;
      std::lock_guard<std::mutex> lock(mu);
      ++scored;
      return Reply(r, json{{"steps_to_goal", missing}}.dump());
    });
    std::unique_ptr<vlm::VlmClient> client = Client(server, provider);
    GrounderConfig oracle;
    std::unique_ptr<Grounder> grounder = std::move(MakeGrounder(oracle)).value();
    for (const Instance& instance : instances_) {
      InstanceResult r =
          RunVlmHeuristicInstance(instance, *grounder, *client, *simulator_, config_);
      EXPECT_TRUE(r.success) << provider << " " << instance.name << ": " << r.error << r.failure;
      EXPECT_EQ(r.method, "vlm-heuristic");
      EXPECT_EQ(r.engine, "gbfs-custom");
      EXPECT_GT(r.usage.vlm_calls, 0);
    }
    EXPECT_EQ(server.request_count(), scored);
    EXPECT_GT(scored, 0);
  }
}

TEST_F(BaselinesTest, HeuristicScoringFailuresAreTheInstancesError) {
  FakeVlmServer server([](const ReceivedRequest& r) { return Reply(r, R"({"estimate": 3})"); });
  std::unique_ptr<vlm::VlmClient> client = Client(server, "openai");
  std::unique_ptr<Grounder> grounder = std::move(MakeGrounder(GrounderConfig{})).value();
  InstanceResult r =
      RunVlmHeuristicInstance(instances_[0], *grounder, *client, *simulator_, config_);
  EXPECT_FALSE(r.success);
  EXPECT_THAT(r.error, HasSubstr("steps_to_goal"));
  // Rejected replies were still calls (the first expansion's children, scored concurrently).
  EXPECT_GE(r.usage.vlm_calls, 1);
  EXPECT_EQ(r.usage.vlm_calls, server.request_count());
}

}  // namespace
}  // namespace symbolizer::eval

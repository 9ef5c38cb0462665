// `eval grounding` on the real ProDG files: the oracle scores 1.0 everywhere (sanity), noise
// lowers only the atoms' F1, and a VLM over real HTTP (a fake answering each problem's truth,
// one answer perturbed by hand) gives the hand-computed per-instance F1, never sees the query's
// own problem among its in-context examples, and a malformed reply is that instance's error.
#include "client/eval/grounding_eval.h"

#include <unistd.h>

#include <fstream>
#include <map>
#include <mutex>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "core/grounding/vlm/prompts.h"
#include "core/grounding/vlm/reply_parser.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/testing/fake_vlm_server.h"

namespace symbolizer::eval {
namespace {

using ::nlohmann::json;
using namespace ::symbolizer::testing;  // the fake VLM server
using ::testing::HasSubstr;

const std::string kProdg = std::string(SYMBOLIZER_SHARED_DIR) + "/data/prodg";

const DomainSummary& Row(const GroundingEvalResult& r, const std::string& domain) {
  for (const DomainSummary& d : r.summaries) {
    if (d.domain == domain) return d;
  }
  static DomainSummary none;
  ADD_FAILURE() << "no row " << domain;
  return none;
}

TEST(GroundingEvalTest, OracleScoresOneOnEveryProdgDomain) {
  absl::StatusOr<std::vector<GroundingDomain>> data = LoadGroundingData(kProdg, {}, 0);
  ASSERT_TRUE(data.ok()) << data.status();
  ASSERT_EQ(data->size(), 3u);
  GroundingEvalConfig config;
  absl::StatusOr<GroundingEvalResult> result = RunGroundingEval(*data, config);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->instances.size(), 21u);
  EXPECT_EQ(result->errors, 0);
  ASSERT_EQ(result->summaries.size(), 4u);  // blocksworld, cooking, hanoi, all
  for (const DomainSummary& d : result->summaries) {
    for (const MeanPrf* m :
         {&d.objects, &d.atoms, &d.goal, &d.objects_lenient, &d.atoms_lenient, &d.goal_lenient}) {
      EXPECT_DOUBLE_EQ(m->f1, 1.0) << d.domain;
    }
  }
  EXPECT_EQ(Row(*result, "all").instances, 21);
  RunInfo info;
  info.command = "test";
  const std::string md = GroundingEvalMarkdown(*result, info);
  EXPECT_THAT(md, HasSubstr("| hanoi | 7 | 1.000 |"));
  json j = GroundingEvalJson(*result, info);
  EXPECT_EQ(j["domains"].size(), 4u);
  EXPECT_EQ(j["instances"].size(), 21u);
  EXPECT_EQ(j["errors"], 0);
}

TEST(GroundingEvalTest, NoiseLowersOnlyTheAtoms) {
  absl::StatusOr<std::vector<GroundingDomain>> data = LoadGroundingData(kProdg, {"hanoi"}, 3);
  ASSERT_TRUE(data.ok()) << data.status();
  ASSERT_EQ(data->size(), 1u);
  EXPECT_EQ((*data)[0].cases.size(), 3u);
  GroundingEvalConfig config;
  config.grounder.backend = "noisy";
  config.grounder.noise.drop_atom_rate = 0.5;
  config.grounder.noise.seed = 3;
  absl::StatusOr<GroundingEvalResult> result = RunGroundingEval(*data, config);
  ASSERT_TRUE(result.ok()) << result.status();
  const DomainSummary& hanoi = Row(*result, "hanoi");
  EXPECT_LT(hanoi.atoms.f1, 1.0);
  EXPECT_DOUBLE_EQ(hanoi.objects.f1, 1.0);
  EXPECT_DOUBLE_EQ(hanoi.goal.f1, 1.0);
}

TEST(GroundingEvalTest, BadInputIsAnError) {
  EXPECT_EQ(LoadGroundingData("/nonexistent", {}, 0).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(LoadGroundingData(kProdg, {"nope"}, 0).status().code(), absl::StatusCode::kNotFound);
  absl::StatusOr<std::vector<GroundingDomain>> data = LoadGroundingData(kProdg + "/hanoi", {}, 1);
  ASSERT_TRUE(data.ok()) << data.status();
  GroundingEvalConfig config;
  config.grounder.backend = "vlm";  // no base URL, no model
  EXPECT_EQ(RunGroundingEval(*data, config).status().code(), absl::StatusCode::kInvalidArgument);
}

// Answers each ProDG problem's truth, identified by the query's image (objects, atoms) or by
// its instruction and object list (goal); records whether an example was the query's own.
class TruthVlm {
 public:
  explicit TruthVlm(const std::vector<GroundingDomain>& data) {
    for (const GroundingDomain& d : data) {
      for (const GroundingCase& c : d.cases) cases_.push_back({&d, &c});
    }
  }

  FakeResponse operator()(const ReceivedRequest& r) {
    json body = json::parse(r.body, nullptr, false);
    const json& messages = body["messages"];
    json schema = body["response_format"]["json_schema"]["schema"];
    // The images of every user turn; the last user turn is the query.
    std::vector<std::string> images;
    std::string query_text;
    for (const json& m : messages) {
      if (m["role"] != "user") continue;
      query_text.clear();
      for (const json& p : m["content"]) {
        if (p["type"] == "image_url") images.push_back(p["image_url"]["url"]);
        if (p["type"] == "text") query_text += p["text"].get<std::string>();
      }
    }
    const Entry* hit = nullptr;
    const bool goal = !schema["properties"].contains("objects") &&
                      query_text.find("Task: turn the instruction") != std::string::npos;
    for (const Entry& e : cases_) {
      if (goal) {
        const std::string key = absl::StrCat(
            "Instruction: ", e.c->instruction,
            "\nObjects: ", vlm::ObjectList(e.c->observation.truth->objects, e.d->vocabulary));
        if (query_text.find(key) != std::string::npos) hit = &e;
      } else if (!images.empty() && images.back().find(absl::Base64Escape(
                                        e.c->observation.image)) != std::string::npos) {
        hit = &e;
        for (size_t i = 0; i + 1 < images.size(); ++i) {
          if (images[i] == images.back()) own_example_ = true;
        }
      }
    }
    if (hit == nullptr) return FakeResponse{400, {}, R"({"error":{"message":"unknown query"}})"};
    const GroundTruth& truth = *hit->c->observation.truth;
    std::string id = absl::StrCat(hit->d->name, "/", hit->c->stem);
    json answer;
    if (schema["properties"].contains("objects")) {
      answer = vlm::ObjectsAnswer(truth.objects);
    } else {
      std::vector<std::string> predicates;
      for (const auto& [name, node] : schema["properties"].items()) predicates.push_back(name);
      std::vector<Atom> atoms = goal ? truth.goal : truth.atoms;
      if (!goal && id == drop_one_atom_of_) atoms.pop_back();
      answer = vlm::AtomsAnswer(hit->d->vocabulary, predicates, atoms, goal);
    }
    std::string text = id == malformed_ ? "I see three blocks." : answer.dump();
    json reply = {{"choices", json::array({{{"message", {{"role", "assistant"}, {"content", text}}},
                                            {"finish_reason", "stop"}}})}};
    return FakeResponse{200, {}, reply.dump()};
  }

  std::string drop_one_atom_of_;
  std::string malformed_;
  bool own_example_ = false;

 private:
  struct Entry {
    const GroundingDomain* d;
    const GroundingCase* c;
  };
  std::vector<Entry> cases_;
};

TEST(GroundingEvalTest, VlmOverHttpScoresWhatTheModelAnswered) {
  absl::StatusOr<std::vector<GroundingDomain>> data =
      LoadGroundingData(kProdg, {"blocksworld", "cooking"}, 3);
  ASSERT_TRUE(data.ok()) << data.status();
  std::mutex mu;
  TruthVlm truth(*data);
  truth.drop_one_atom_of_ = "cooking/problem2";
  truth.malformed_ = "blocksworld/problem3";
  FakeVlmServer server([&](const ReceivedRequest& r) {
    std::lock_guard<std::mutex> lock(mu);
    return truth(r);
  });
  const std::string key = absl::StrCat(::testing::TempDir(), "/grounding_eval_key_", getpid());
  std::ofstream(key) << "sk-eval";
  GroundingEvalConfig config;
  config.grounder.backend = "vlm";
  config.grounder.vlm.provider = "openai";
  config.grounder.vlm.base_url = server.url() + "/v1";
  config.grounder.vlm.model = "m";
  config.grounder.vlm.api_key_file = key;
  config.grounder.vlm.max_retries = 0;
  config.grounder.vlm.num_examples = 2;  // from the query's own domain folder
  absl::StatusOr<GroundingEvalResult> result = RunGroundingEval(*data, config);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_FALSE(truth.own_example_);
  ASSERT_EQ(result->instances.size(), 6u);
  EXPECT_EQ(result->errors, 1);
  for (const GroundingInstanceResult& r : result->instances) {
    const std::string id = absl::StrCat(r.score.domain, "/", r.score.instance);
    if (id == "blocksworld/problem3") {
      EXPECT_THAT(r.error, HasSubstr("not valid JSON"));
      EXPECT_DOUBLE_EQ(r.score.objects.f1, 0.0);
      continue;
    }
    EXPECT_TRUE(r.error.empty()) << id << ": " << r.error;
    EXPECT_DOUBLE_EQ(r.score.objects.f1, 1.0) << id;
    EXPECT_DOUBLE_EQ(r.score.goal.f1, 1.0) << id;
    if (id == "cooking/problem2") {
      // One true atom missing: TP = n - 1, FN = 1, FP = 0.
      const double n = static_cast<double>(r.score.atoms.truth);
      EXPECT_DOUBLE_EQ(r.score.atoms.f1, 2 * (n - 1) / (2 * (n - 1) + 1));
      EXPECT_DOUBLE_EQ(r.score.atoms.precision, 1.0);
    } else {
      EXPECT_DOUBLE_EQ(r.score.atoms.f1, 1.0) << id;
    }
    EXPECT_EQ(r.usage.vlm_calls, 3) << id;  // objects, atoms, goal
  }
  // The malformed reply's call is not counted: a failed Grounder call carries no usage.
  EXPECT_EQ(result->usage.vlm_calls, server.request_count() - 1);
}

}  // namespace
}  // namespace symbolizer::eval

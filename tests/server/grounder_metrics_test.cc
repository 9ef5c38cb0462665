// The grounder's Prometheus counters fed by a real VLM backend: a grounding service with the
// vlm backend talks to a loopback HTTP server speaking the OpenAI Chat Completions wire format
// (tests/testing/fake_vlm_server.h); after GroundObjects calls through gRPC, the VLM-call,
// token and cache-hit counters have grown by what the replies reported.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "client/channel.h"
#include "client/grounding_client.h"
#include "core/grounding/grounder_factory.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "server/common/metrics.h"
#include "server/common/server_runner.h"
#include "server/grounding/grounding_service.h"
#include "tests/grounding/grounding_test_util.h"
#include "tests/testing/fake_vlm_server.h"
#include "tests/testing/metrics.h"

namespace symbolizer {
namespace {

using nlohmann::json;
using testing::FakeResponse;
using testing::FakeVlmServer;
using testing::ReceivedRequest;

TEST(GrounderMetricsTest, VlmCallsTokensAndCacheHitsAreCounted) {
  FakeVlmServer vlm([](const ReceivedRequest&) {
    json choice = {
        {"index", 0},
        {"message",
         {{"role", "assistant"}, {"content", R"({"objects":[{"name":"a","type":"block"}]})"}}},
        {"finish_reason", "stop"}};
    return FakeResponse{200,
                        {},
                        json{{"id", "c1"},
                             {"object", "chat.completion"},
                             {"choices", json::array({choice})},
                             {"usage", {{"prompt_tokens", 11}, {"completion_tokens", 7}}}}
                            .dump()};
  });
  const std::string dir = absl::StrCat(::testing::TempDir(), "/grounder_metrics_", getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/key") << "test-key\n";

  GrounderConfig config;
  config.backend = "vlm";
  config.vlm.base_url = vlm.url() + "/v1";
  config.vlm.model = "test-model";
  config.vlm.api_key_file = dir + "/key";
  config.vlm.max_retries = 0;
  config.vlm.cache_dir = dir + "/cache";
  config.vlm.cache_mode = "record";
  absl::StatusOr<std::unique_ptr<Grounder>> grounder = MakeGrounder(config);
  ASSERT_TRUE(grounder.ok()) << grounder.status();
  server::ServerRunner runner(server::ServerOptions{});
  server::GroundingServiceImpl service(**grounder, runner.metrics(),
                                       server::DescribedAs(*DescribeGrounder(config)));
  auto CounterValue = [&](const std::string& name, const std::string& kind = "") {
    return testing::MetricValue(runner.metrics(), name,
                                kind.empty() ? std::map<std::string, std::string>{}
                                             : std::map<std::string, std::string>{{"kind", kind}});
  };
  runner.AddService(&service, server::kGroundingServiceName);
  ASSERT_TRUE(runner.Start().ok());

  const double calls = CounterValue("symbolizer_grounder_vlm_calls_total");
  const double prompt = CounterValue("symbolizer_grounder_tokens_total", "prompt");
  const double completion = CounterValue("symbolizer_grounder_tokens_total", "completion");
  const double hits = CounterValue("symbolizer_grounder_cache_hits_total");
  ASSERT_GE(calls, 0);

  const Vocabulary vocabulary =
      testing::LoadDomain(testing::ProdgDir("blocksworld") + "/domain.pddl").vocabulary();
  Observation observation;
  observation.text = "block a lies on the table";
  client::GroundingClient client(client::MakeChannel(runner.address()));
  for (int i = 0; i < 2; ++i) {  // the second call is answered from the reply cache
    absl::StatusOr<GroundedState> state =
        client.GroundObjects(vocabulary, observation, Deadline::In(absl::Seconds(30)));
    ASSERT_TRUE(state.ok()) << state.status();
    ASSERT_EQ(state->objects.size(), 1u);
  }
  EXPECT_EQ(vlm.request_count(), 1);
  EXPECT_EQ(CounterValue("symbolizer_grounder_vlm_calls_total"), calls + 1);
  EXPECT_EQ(CounterValue("symbolizer_grounder_tokens_total", "prompt"), prompt + 11);
  EXPECT_EQ(CounterValue("symbolizer_grounder_tokens_total", "completion"), completion + 7);
  EXPECT_EQ(CounterValue("symbolizer_grounder_cache_hits_total"), hits + 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace symbolizer

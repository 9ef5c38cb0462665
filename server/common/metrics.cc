#include "server/common/metrics.h"

#include <string>

#include "core/util/build_info.h"
#include "prometheus/gauge.h"

namespace symbolizer::server {
namespace {

// From 0.5 ms (a small Expand on loopback) to a minute (a long Plan).
const prometheus::Histogram::BucketBoundaries& LatencyBuckets() {
  static const auto* buckets = new prometheus::Histogram::BucketBoundaries{
      0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60};
  return *buckets;
}

prometheus::Family<prometheus::Counter>& CounterFamily(prometheus::Registry& registry,
                                                       const char* name, const char* help) {
  return prometheus::BuildCounter().Name(name).Help(help).Register(registry);
}

void AddIfPositive(prometheus::Counter& counter, int64_t n) {
  if (n > 0) counter.Increment(static_cast<double>(n));
}

}  // namespace

Metrics& Metrics::Get() {
  static Metrics* metrics = new Metrics();  // never destroyed: servers may outlive main's locals
  return *metrics;
}

Metrics::Metrics()
    : registry_(std::make_shared<prometheus::Registry>()),
      rpc_total_(CounterFamily(*registry_, "symbolizer_rpc_total",
                               "RPCs finished, by service, method and gRPC status code")),
      rpc_duration_(prometheus::BuildHistogram()
                        .Name("symbolizer_rpc_duration_seconds")
                        .Help("RPC latency from the first metadata to the final status")
                        .Register(*registry_)),
      auth_failures_(CounterFamily(*registry_, "symbolizer_auth_failures_total",
                                   "calls refused with UNAUTHENTICATED by the bearer-token check")
                         .Add({})),
      plans_(CounterFamily(*registry_, "symbolizer_planner_plans_total",
                           "plans finished, by search outcome")),
      expansions_(CounterFamily(*registry_, "symbolizer_planner_expansions_total",
                                "states expanded by the planner's searches")
                      .Add({})),
      successor_calls_(CounterFamily(*registry_, "symbolizer_planner_successor_calls_total",
                                     "successor-generator calls (Expand batches) of the searches")
                           .Add({})),
      vlm_calls_(CounterFamily(*registry_, "symbolizer_grounder_vlm_calls_total",
                               "requests the grounder sent to its VLM")
                     .Add({})),
      cache_hits_(CounterFamily(*registry_, "symbolizer_grounder_cache_hits_total",
                                "VLM replies served from the reply cache")
                      .Add({})),
      tokens_(CounterFamily(*registry_, "symbolizer_grounder_tokens_total",
                            "VLM tokens, by kind (prompt or completion)")),
      prompt_tokens_(tokens_.Add({{"kind", "prompt"}})),
      completion_tokens_(tokens_.Add({{"kind", "completion"}})),
      expanded_states_(CounterFamily(*registry_, "symbolizer_sim_expanded_states_total",
                                     "states the simulator expanded in Expand batches")
                           .Add({})),
      successors_(CounterFamily(*registry_, "symbolizer_sim_successors_total",
                                "successor states the simulator returned from Expand")
                      .Add({})) {
  // The Prometheus "info" idiom: a constant 1 whose labels say what is running.
  prometheus::BuildGauge()
      .Name("symbolizer_build_info")
      .Help("version, build type and source revision of this binary (always 1)")
      .Register(*registry_)
      .Add({{"version", kVersion}, {"build_type", kBuildType}, {"revision", kGitRevision}})
      .Set(1);
}

void Metrics::RecordRpc(absl::string_view service, absl::string_view method, absl::string_view code,
                        double seconds) {
  const std::string s(service), m(method);
  rpc_total_.Add({{"service", s}, {"method", m}, {"code", std::string(code)}}).Increment();
  rpc_duration_.Add({{"service", s}, {"method", m}}, LatencyBuckets()).Observe(seconds);
}

void Metrics::RecordAuthFailure() { auth_failures_.Increment(); }

void Metrics::RecordPlan(absl::string_view outcome, int64_t expanded, int64_t successor_calls) {
  plans_.Add({{"outcome", std::string(outcome)}}).Increment();
  AddIfPositive(expansions_, expanded);
  AddIfPositive(successor_calls_, successor_calls);
}

void Metrics::RecordGrounding(int64_t vlm_calls, int64_t cache_hits, int64_t prompt_tokens,
                              int64_t completion_tokens) {
  AddIfPositive(vlm_calls_, vlm_calls);
  AddIfPositive(cache_hits_, cache_hits);
  AddIfPositive(prompt_tokens_, prompt_tokens);
  AddIfPositive(completion_tokens_, completion_tokens);
}

void Metrics::RecordExpand(int64_t states, int64_t successors) {
  AddIfPositive(expanded_states_, states);
  AddIfPositive(successors_, successors);
}

}  // namespace symbolizer::server

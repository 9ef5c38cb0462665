#include "server/common/metrics.h"

#include <map>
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

Metrics::Metrics()
    : registry_(std::make_shared<prometheus::Registry>()),
      started_(CounterFamily(*registry_, "grpc_server_call_started_total",
                             "calls the server started, by method")),
      in_flight_(prometheus::BuildGauge()
                     .Name("grpc_server_calls_in_flight")
                     .Help("calls started and not yet finished, by method")
                     .Register(*registry_)),
      duration_(prometheus::BuildHistogram()
                    .Name("grpc_server_call_duration_seconds")
                    .Help("from the first metadata to the final status, by method and status")
                    .Register(*registry_)),
      auth_failures_(CounterFamily(*registry_, "symbolizer_auth_failures_total",
                                   "calls refused with UNAUTHENTICATED by the bearer-token check")
                         .Add({})) {
  // The Prometheus "info" idiom: a constant 1 whose labels say what is running.
  prometheus::BuildGauge()
      .Name("symbolizer_build_info")
      .Help("version, build type and source revision of this binary (always 1)")
      .Register(*registry_)
      .Add({{"version", kVersion}, {"build_type", kBuildType}, {"revision", kGitRevision}})
      .Set(1);
}

void Metrics::RpcStarted(absl::string_view method) {
  const std::map<std::string, std::string> labels = {{"grpc_method", std::string(method)}};
  started_.Add(labels).Increment();
  in_flight_.Add(labels).Increment();
}

void Metrics::RpcFinished(absl::string_view method, absl::string_view status, double seconds) {
  const std::string m(method);
  in_flight_.Add({{"grpc_method", m}}).Decrement();
  duration_.Add({{"grpc_method", m}, {"grpc_status", std::string(status)}}, LatencyBuckets())
      .Observe(seconds);
}

void Metrics::RecordAuthFailure() { auth_failures_.Increment(); }

PlannerMetrics::PlannerMetrics(Metrics& metrics)
    : plans_(CounterFamily(*metrics.registry(), "symbolizer_planner_plans_total",
                           "plans finished, by search outcome")),
      expansions_(CounterFamily(*metrics.registry(), "symbolizer_planner_expansions_total",
                                "states expanded by the planner's searches")
                      .Add({})),
      successor_calls_(CounterFamily(*metrics.registry(),
                                     "symbolizer_planner_successor_calls_total",
                                     "successor-generator calls (Expand batches) of the searches")
                           .Add({})) {}

void PlannerMetrics::RecordPlan(absl::string_view outcome, int64_t expanded,
                                int64_t successor_calls) {
  plans_.Add({{"outcome", std::string(outcome)}}).Increment();
  AddIfPositive(expansions_, expanded);
  AddIfPositive(successor_calls_, successor_calls);
}

namespace {
prometheus::Family<prometheus::Counter>& Tokens(Metrics& metrics) {
  return CounterFamily(*metrics.registry(), "symbolizer_grounder_tokens_total",
                       "VLM tokens, by kind (prompt or completion)");
}
}  // namespace

GrounderMetrics::GrounderMetrics(Metrics& metrics)
    : vlm_calls_(CounterFamily(*metrics.registry(), "symbolizer_grounder_vlm_calls_total",
                               "requests the grounder sent to its VLM")
                     .Add({})),
      cache_hits_(CounterFamily(*metrics.registry(), "symbolizer_grounder_cache_hits_total",
                                "VLM replies served from the reply cache")
                      .Add({})),
      prompt_tokens_(Tokens(metrics).Add({{"kind", "prompt"}})),
      completion_tokens_(Tokens(metrics).Add({{"kind", "completion"}})) {}

void GrounderMetrics::RecordGrounding(int64_t vlm_calls, int64_t cache_hits, int64_t prompt_tokens,
                                      int64_t completion_tokens) {
  AddIfPositive(vlm_calls_, vlm_calls);
  AddIfPositive(cache_hits_, cache_hits);
  AddIfPositive(prompt_tokens_, prompt_tokens);
  AddIfPositive(completion_tokens_, completion_tokens);
}

namespace {

prometheus::Family<prometheus::Counter>& ExpandCalls(Metrics& metrics) {
  // Registering a family again returns the one registered first.
  return CounterFamily(*metrics.registry(), "symbolizer_sim_expand_calls_total",
                       "Expand calls, by where they ran: on the gRPC thread that received them "
                       "(cheap batches of known tasks) or on a worker");
}

}  // namespace

SimulatorMetrics::SimulatorMetrics(Metrics& metrics)
    : expanded_states_(CounterFamily(*metrics.registry(), "symbolizer_sim_expanded_states_total",
                                     "states the simulator expanded in Expand batches")
                           .Add({})),
      successors_(CounterFamily(*metrics.registry(), "symbolizer_sim_successors_total",
                                "successor states the simulator returned from Expand")
                      .Add({})),
      on_grpc_thread_(ExpandCalls(metrics).Add({{"thread", "grpc"}})),
      on_worker_(ExpandCalls(metrics).Add({{"thread", "worker"}})) {}

void SimulatorMetrics::RecordExpand(int64_t states, int64_t successors) {
  AddIfPositive(expanded_states_, states);
  AddIfPositive(successors_, successors);
}

void SimulatorMetrics::RecordExpandThread(bool on_grpc_thread) {
  (on_grpc_thread ? on_grpc_thread_ : on_worker_).Increment();
}

ExecutionMetrics::ExecutionMetrics(Metrics& metrics)
    : active(prometheus::BuildGauge()
                 .Name("symbolizer_execution_sessions_active")
                 .Help("Execution sessions open now")
                 .Register(*metrics.registry())
                 .Add({})),
      ended(CounterFamily(*metrics.registry(), "symbolizer_execution_sessions_total",
                          "Execution sessions ended, by final status")),
      divergences(CounterFamily(*metrics.registry(), "symbolizer_execution_divergences_total",
                                "Reports whose observed state diverged from the prediction")
                      .Add({})),
      replans(CounterFamily(*metrics.registry(), "symbolizer_execution_replans_total",
                            "Replans from an observed state")
                  .Add({})) {}

}  // namespace symbolizer::server

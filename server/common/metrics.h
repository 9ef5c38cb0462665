// Prometheus metrics of one server process (prometheus-cpp). A process makes one Metrics and
// hands it to its ServerRunner and its services; nothing reaches it any other way. RPC series
// follow gRPC's own metric conventions (its OpenTelemetry instruments, in Prometheus form), and
// each service registers only its own families, so a process exports just what it serves.
#ifndef SYMBOLIZER_SERVER_COMMON_METRICS_H_
#define SYMBOLIZER_SERVER_COMMON_METRICS_H_

#include <cstdint>
#include <memory>

#include "absl/strings/string_view.h"
#include "prometheus/counter.h"
#include "prometheus/family.h"
#include "prometheus/gauge.h"
#include "prometheus/histogram.h"
#include "prometheus/registry.h"

namespace symbolizer::server {

class Metrics {
 public:
  Metrics();
  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;

  const std::shared_ptr<prometheus::Registry>& registry() const { return registry_; }

  // grpc_server_call_started_total{grpc_method} and grpc_server_calls_in_flight{grpc_method};
  // `method` is "package.Service/Method", or "other" for a method this binary does not know.
  void RpcStarted(absl::string_view method);
  // grpc_server_call_duration_seconds{grpc_method, grpc_status} (status as "OK",
  // "INVALID_ARGUMENT", ...), and the call leaves the in-flight gauge.
  void RpcFinished(absl::string_view method, absl::string_view status, double seconds);
  // Calls the bearer-token check refused before any service saw them.
  void RecordAuthFailure();

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>& started_;
  prometheus::Family<prometheus::Gauge>& in_flight_;
  prometheus::Family<prometheus::Histogram>& duration_;
  prometheus::Counter& auth_failures_;
};

// The planner's counters (symbolizer_planner_*), registered by the services that plan.
class PlannerMetrics {
 public:
  explicit PlannerMetrics(Metrics& metrics);
  // One finished plan (outcome name as SearchOutcomeName gives it).
  void RecordPlan(absl::string_view outcome, int64_t expanded, int64_t successor_calls);

 private:
  prometheus::Family<prometheus::Counter>& plans_;
  prometheus::Counter& expansions_;
  prometheus::Counter& successor_calls_;
};

// The grounder's counters (symbolizer_grounder_*).
class GrounderMetrics {
 public:
  explicit GrounderMetrics(Metrics& metrics);
  void RecordGrounding(int64_t vlm_calls, int64_t cache_hits, int64_t prompt_tokens,
                       int64_t completion_tokens);

 private:
  prometheus::Counter& vlm_calls_;
  prometheus::Counter& cache_hits_;
  prometheus::Counter& prompt_tokens_;
  prometheus::Counter& completion_tokens_;
};

// The simulator's counters (symbolizer_sim_*).
class SimulatorMetrics {
 public:
  explicit SimulatorMetrics(Metrics& metrics);
  // One Expand batch.
  void RecordExpand(int64_t states, int64_t successors);
  // Where an Expand call ran: on the gRPC thread that received it, or on a worker.
  void RecordExpandThread(bool on_grpc_thread);

 private:
  prometheus::Counter& expanded_states_;
  prometheus::Counter& successors_;
  prometheus::Counter& on_grpc_thread_;
  prometheus::Counter& on_worker_;
};

// The execution service's sessions (symbolizer_execution_*).
class ExecutionMetrics {
 public:
  explicit ExecutionMetrics(Metrics& metrics);
  prometheus::Gauge& active;                       // sessions open now
  prometheus::Family<prometheus::Counter>& ended;  // by final status
  prometheus::Counter& divergences;
  prometheus::Counter& replans;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_METRICS_H_

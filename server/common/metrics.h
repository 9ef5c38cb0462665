// Prometheus metrics of a server process (prometheus-cpp): RPC counts by status code and
// latencies for every service (recorded by the RPC observer, rpc_observer.h), plus the domain
// counters the services add. One registry per process; ServerRunner serves it on
// --metrics_listen at /metrics.
#ifndef SYMBOLIZER_SERVER_COMMON_METRICS_H_
#define SYMBOLIZER_SERVER_COMMON_METRICS_H_

#include <cstdint>
#include <memory>

#include "absl/strings/string_view.h"
#include "prometheus/counter.h"
#include "prometheus/family.h"
#include "prometheus/histogram.h"
#include "prometheus/registry.h"

namespace symbolizer::server {

class Metrics {
 public:
  // The process-wide instance (the three services of an embedded process share it; the
  // `service` label tells them apart).
  static Metrics& Get();

  const std::shared_ptr<prometheus::Registry>& registry() const { return registry_; }

  // symbolizer_rpc_total{service,method,code} and symbolizer_rpc_duration_seconds{service,method}.
  void RecordRpc(absl::string_view service, absl::string_view method, absl::string_view code,
                 double seconds);
  // Calls the bearer-token check refused before any service saw them.
  void RecordAuthFailure();
  // Planner: one finished plan (outcome name as SearchOutcomeName gives it).
  void RecordPlan(absl::string_view outcome, int64_t expanded, int64_t successor_calls);
  // Grounder: the usage of one grounding call.
  void RecordGrounding(int64_t vlm_calls, int64_t cache_hits, int64_t prompt_tokens,
                       int64_t completion_tokens);
  // Simulator: one Expand batch.
  void RecordExpand(int64_t states, int64_t successors);

  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;

 private:
  Metrics();

  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>& rpc_total_;
  prometheus::Family<prometheus::Histogram>& rpc_duration_;
  prometheus::Counter& auth_failures_;
  prometheus::Family<prometheus::Counter>& plans_;
  prometheus::Counter& expansions_;
  prometheus::Counter& successor_calls_;
  prometheus::Counter& vlm_calls_;
  prometheus::Counter& cache_hits_;
  prometheus::Family<prometheus::Counter>& tokens_;
  prometheus::Counter& prompt_tokens_;
  prometheus::Counter& completion_tokens_;
  prometheus::Counter& expanded_states_;
  prometheus::Counter& successors_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_COMMON_METRICS_H_

#include "server/planner/replica_metrics.h"

#include "absl/status/status.h"

namespace symbolizer::server {

ReplicaMetrics::ReplicaMetrics(Metrics& metrics)
    : attempts_(prometheus::BuildCounter()
                    .Name("symbolizer_simulator_client_attempts_total")
                    .Help("simulator call attempts (Reset, Step, Render, ListWorlds, Expand "
                          "sub-batches) by replica and status")
                    .Register(*metrics.registry())),
      failovers_(prometheus::BuildCounter()
                     .Name("symbolizer_simulator_client_failovers_total")
                     .Help("simulator calls retried on another replica after failing on this one")
                     .Register(*metrics.registry())) {}

void ReplicaMetrics::OnAttempt(const std::string& replica, absl::StatusCode code) {
  attempts_.Add({{"replica", replica}, {"grpc_status", absl::StatusCodeToString(code)}})
      .Increment();
}

void ReplicaMetrics::OnFailover(const std::string& from, const std::string&) {
  failovers_.Add({{"replica", from}}).Increment();
}

}  // namespace symbolizer::server

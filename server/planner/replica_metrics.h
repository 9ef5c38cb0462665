// The planner's view of its simulator replicas in its metrics: a RemoteSimulator's
// ReplicaObserver that counts every attempt by replica and status and every fail-over away from
// a replica (symbolizer_simulator_client_*). Registered only by the processes that call remote
// replicas: symbolizer-planner with --sim, and the embedded services given simulator addresses.
#ifndef SYMBOLIZER_SERVER_PLANNER_REPLICA_METRICS_H_
#define SYMBOLIZER_SERVER_PLANNER_REPLICA_METRICS_H_

#include <string>

#include "client/remote_simulator.h"
#include "prometheus/counter.h"
#include "prometheus/family.h"
#include "server/common/metrics.h"

namespace symbolizer::server {

class ReplicaMetrics final : public client::ReplicaObserver {
 public:
  explicit ReplicaMetrics(Metrics& metrics);

  // symbolizer_simulator_client_attempts_total{replica, grpc_status}.
  void OnAttempt(const std::string& replica, absl::StatusCode code) override;
  // symbolizer_simulator_client_failovers_total{replica}, replica = the one failed away from.
  void OnFailover(const std::string& from, const std::string& to) override;

 private:
  prometheus::Family<prometheus::Counter>& attempts_;
  prometheus::Family<prometheus::Counter>& failovers_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_PLANNER_REPLICA_METRICS_H_

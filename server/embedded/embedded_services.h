// All three services in one process, each a real gRPC server on a loopback ephemeral port. The
// planner calls the local simulator and grounder in-process (same plans and expansion counts as
// over gRPC, without an RPC per Expand batch) and remote ones, when given, over gRPC with
// fan-out and fail-over as in a deployment. This is the `symbolizer` CLI's embedded default (no
// --planner) and the integration tests' fixture.
#ifndef SYMBOLIZER_SERVER_EMBEDDED_EMBEDDED_SERVICES_H_
#define SYMBOLIZER_SERVER_EMBEDDED_EMBEDDED_SERVICES_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/remote_grounder.h"
#include "client/remote_simulator.h"
#include "core/grounding/grounder_config.h"
#include "server/common/server_runner.h"
#include "server/execution/execution_service.h"
#include "server/grounding/grounding_service.h"
#include "server/planner/planner_service.h"
#include "server/planner/replica_metrics.h"
#include "server/simulator/simulator_service.h"
#include "sim/simulator.h"
#include "sim/world/world.h"

namespace symbolizer::server {

struct EmbeddedOptions {
  GrounderConfig grounder;  // default: oracle
  PlannerServiceOptions planner;
  ExecutionServiceOptions execution;
  size_t expand_batch = 64;        // states a search step expands (per Expand RPC when remote)
  size_t expand_in_flight = 4;     // sub-batches of one Expand step in flight at once
  std::string host = "127.0.0.1";  // every server listens on host:0
  // Running services to use over gRPC instead of local ones (the planner always runs here).
  std::vector<std::string> sim_addresses;
  std::string grounder_address;
};

class EmbeddedServices {
 public:
  // Builds the worlds and the grounder and starts the three servers. INVALID_ARGUMENT for a bad
  // grounder config, UNAVAILABLE when a port cannot be bound.
  static absl::StatusOr<std::unique_ptr<EmbeddedServices>> Start(const EmbeddedOptions& options);
  // Shuts the servers down, planner first.
  ~EmbeddedServices();

  std::string planner_address() const { return planner_runner_->address(); }
  // The first simulator the planner uses (local or given).
  std::string simulator_address() const { return sim_addresses_.front(); }
  std::string grounder_address() const { return grounder_address_; }
  // The process's metrics, which its three servers count in.
  const Metrics& metrics() const { return *metrics_; }

  EmbeddedServices() = default;

 private:
  std::vector<std::string> sim_addresses_;
  std::string grounder_address_;
  // Members are destroyed in reverse order: each server stops before the service it serves.
  // One process, one set of metrics, shared by its three servers and their services.
  std::shared_ptr<Metrics> metrics_ = std::make_shared<Metrics>();
  sim::WorldRegistry registry_;
  std::unique_ptr<sim::Simulator> simulator_;
  std::unique_ptr<SimulatorServiceImpl> sim_service_;
  std::unique_ptr<ServerRunner> sim_runner_;

  std::unique_ptr<Grounder> grounder_;
  std::unique_ptr<GroundingServiceImpl> grounder_service_;
  std::unique_ptr<ServerRunner> grounder_runner_;

  std::unique_ptr<ReplicaMetrics> replica_metrics_;  // observes remote_simulator_
  std::unique_ptr<client::RemoteSimulator> remote_simulator_;
  std::unique_ptr<client::RemoteGrounder> remote_grounder_;
  std::unique_ptr<PlannerServiceImpl> planner_service_;
  // Hosted by the planner's server, as in symbolizer-planner.
  std::unique_ptr<ExecutionServiceImpl> execution_service_;
  std::unique_ptr<GroundingServiceImpl> grounding_proxy_;
  std::unique_ptr<ServerRunner> planner_runner_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_EMBEDDED_EMBEDDED_SERVICES_H_

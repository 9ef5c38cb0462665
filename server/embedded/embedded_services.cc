#include "server/embedded/embedded_services.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "client/channel.h"
#include "core/grounding/grounder_factory.h"
#include "core/util/status_macros.h"

namespace symbolizer::server {

absl::StatusOr<std::unique_ptr<EmbeddedServices>> EmbeddedServices::Start(
    const EmbeddedOptions& options) {
  auto s = std::make_unique<EmbeddedServices>();
  ServerOptions server_options;
  server_options.listen = absl::StrCat(options.host, ":0");
  server_options.metrics = s->metrics_;

  // Local services are also served over gRPC (for the CLI's render and replay calls and for
  // other clients), but the planner calls them in-process: no RPC where none is needed.
  SimulatorPort* simulator = nullptr;
  s->sim_addresses_ = options.sim_addresses;
  if (s->sim_addresses_.empty()) {
    sim::RegisterBuiltinWorlds(s->registry_);
    // The remote batch size, so that a plan expands exactly as it would over remote replicas.
    s->simulator_ = std::make_unique<sim::Simulator>(s->registry_, /*cache_capacity=*/64,
                                                     TaskLimits{}, absl::Seconds(60),
                                                     std::max<size_t>(1, options.expand_batch));
    s->sim_service_ = std::make_unique<SimulatorServiceImpl>(*s->simulator_, *s->metrics_);
    s->sim_runner_ = std::make_unique<ServerRunner>(server_options);
    s->sim_runner_->AddService(s->sim_service_.get(), kSimulatorServiceName);
    SYM_RETURN_IF_ERROR(s->sim_runner_->Start());
    s->sim_addresses_.push_back(s->sim_runner_->address());
    simulator = s->simulator_.get();
  } else {
    client::RemoteSimulatorOptions remote;
    remote.batch_size = options.expand_batch;
    remote.max_in_flight = std::max<size_t>(1, options.expand_in_flight);
    s->replica_metrics_ = std::make_unique<ReplicaMetrics>(*s->metrics_);
    remote.observer = s->replica_metrics_.get();
    SYM_ASSIGN_OR_RETURN(s->remote_simulator_,
                         client::RemoteSimulator::Connect(s->sim_addresses_, remote));
    simulator = s->remote_simulator_.get();
  }

  Grounder* grounder = nullptr;
  GrounderDescriber describe;  // for the planner's proxy of the grounding service
  s->grounder_address_ = options.grounder_address;
  if (s->grounder_address_.empty()) {
    SYM_ASSIGN_OR_RETURN(s->grounder_, MakeGrounder(options.grounder));
    SYM_ASSIGN_OR_RETURN(GrounderDescription description, DescribeGrounder(options.grounder));
    describe = DescribedAs(std::move(description));
    s->grounder_service_ =
        std::make_unique<GroundingServiceImpl>(*s->grounder_, *s->metrics_, describe);
    s->grounder_runner_ = std::make_unique<ServerRunner>(server_options);
    s->grounder_runner_->AddService(s->grounder_service_.get(), kGroundingServiceName);
    SYM_RETURN_IF_ERROR(s->grounder_runner_->Start());
    s->grounder_address_ = s->grounder_runner_->address();
    grounder = s->grounder_.get();
  } else {
    s->remote_grounder_ =
        std::make_unique<client::RemoteGrounder>(client::MakeChannel(s->grounder_address_));
    grounder = s->remote_grounder_.get();
    describe = [remote = s->remote_grounder_.get()](const Deadline& d) {
      return remote->Describe(d);
    };
  }

  s->planner_service_ =
      std::make_unique<PlannerServiceImpl>(*simulator, *grounder, *s->metrics_, options.planner);
  s->execution_service_ = std::make_unique<ExecutionServiceImpl>(*simulator, *grounder,
                                                                 *s->metrics_, options.execution);
  s->grounding_proxy_ = std::make_unique<GroundingServiceImpl>(*grounder, *s->metrics_, describe);
  s->planner_runner_ = std::make_unique<ServerRunner>(server_options);
  s->planner_runner_->AddService(s->planner_service_.get(), kPlannerServiceName);
  s->planner_runner_->AddService(s->execution_service_.get(), kExecutionServiceName);
  s->planner_runner_->AddService(s->grounding_proxy_.get(), kGroundingServiceName);
  SYM_RETURN_IF_ERROR(s->planner_runner_->Start());
  return s;
}

EmbeddedServices::~EmbeddedServices() {
  if (planner_runner_) planner_runner_->Shutdown();
  planner_runner_.reset();
  if (grounder_runner_) grounder_runner_->Shutdown();
  grounder_runner_.reset();
  if (sim_runner_) sim_runner_->Shutdown();
  sim_runner_.reset();
}

}  // namespace symbolizer::server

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

  s->sim_addresses_ = options.sim_addresses;
  if (s->sim_addresses_.empty()) {
    sim::RegisterBuiltinWorlds(s->registry_);
    s->simulator_ = std::make_unique<sim::Simulator>(s->registry_);
    s->sim_service_ = std::make_unique<SimulatorServiceImpl>(*s->simulator_);
    s->sim_runner_ = std::make_unique<ServerRunner>(server_options);
    s->sim_runner_->AddService(s->sim_service_.get(), kSimulatorServiceName);
    SYM_RETURN_IF_ERROR(s->sim_runner_->Start());
    s->sim_addresses_.push_back(s->sim_runner_->address());
  }

  s->grounder_address_ = options.grounder_address;
  if (s->grounder_address_.empty()) {
    SYM_ASSIGN_OR_RETURN(s->grounder_, MakeGrounder(options.grounder));
    s->grounder_service_ = std::make_unique<GroundingServiceImpl>(*s->grounder_);
    s->grounder_runner_ = std::make_unique<ServerRunner>(server_options);
    s->grounder_runner_->AddService(s->grounder_service_.get(), kGroundingServiceName);
    SYM_RETURN_IF_ERROR(s->grounder_runner_->Start());
    s->grounder_address_ = s->grounder_runner_->address();
  }

  client::RemoteSimulatorOptions remote;
  remote.batch_size = options.expand_batch;
  remote.max_in_flight = std::max<size_t>(1, options.expand_in_flight);
  SYM_ASSIGN_OR_RETURN(s->remote_simulator_,
                       client::RemoteSimulator::Connect(s->sim_addresses_, remote));
  s->remote_grounder_ =
      std::make_unique<client::RemoteGrounder>(client::MakeChannel(s->grounder_address_));
  s->planner_service_ = std::make_unique<PlannerServiceImpl>(
      *s->remote_simulator_, *s->remote_grounder_, options.planner);
  s->execution_service_ = std::make_unique<ExecutionServiceImpl>(
      *s->remote_simulator_, *s->remote_grounder_, options.execution);
  s->grounding_proxy_ = std::make_unique<GroundingServiceImpl>(*s->remote_grounder_);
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

// SimulatorServiceImpl: the SimulatorService RPCs over an in-process sim::Simulator. A thin
// adapter (convert, call the simulator, ToGrpcStatus); it keeps no per-client state, so replicas
// are interchangeable. Expand is the planner's hot path and avoids per-state messages.
#ifndef SYMBOLIZER_SERVER_SIMULATOR_SIMULATOR_SERVICE_H_
#define SYMBOLIZER_SERVER_SIMULATOR_SIMULATOR_SERVICE_H_

#include "sim/simulator.h"
#include "symbolizer/v1/simulator.grpc.pb.h"

namespace symbolizer::server {

inline constexpr char kSimulatorServiceName[] = "symbolizer.v1.SimulatorService";

class SimulatorServiceImpl final : public v1::SimulatorService::Service {
 public:
  // Borrows `simulator`, which must outlive the service.
  explicit SimulatorServiceImpl(sim::Simulator& simulator) : simulator_(simulator) {}

  grpc::Status ListWorlds(grpc::ServerContext* context, const v1::ListWorldsRequest* request,
                          v1::ListWorldsResponse* response) override;
  grpc::Status Reset(grpc::ServerContext* context, const v1::ResetRequest* request,
                     v1::ResetResponse* response) override;
  grpc::Status Step(grpc::ServerContext* context, const v1::StepRequest* request,
                    v1::StepResponse* response) override;
  grpc::Status Expand(grpc::ServerContext* context, const v1::ExpandRequest* request,
                      v1::ExpandResponse* response) override;
  grpc::Status Render(grpc::ServerContext* context, const v1::RenderRequest* request,
                      v1::RenderResponse* response) override;
  grpc::Status GroundTruth(grpc::ServerContext* context, const v1::GroundTruthRequest* request,
                           v1::GroundTruthResponse* response) override;

 private:
  sim::Simulator& simulator_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_SIMULATOR_SIMULATOR_SERVICE_H_

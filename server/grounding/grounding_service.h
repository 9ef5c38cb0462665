// GroundingServiceImpl: the GroundingService RPCs over one core Grounder (oracle, noisy or VLM,
// chosen when the server starts). A thin adapter: convert, bridge the deadline, call the
// grounder, ToGrpcStatus. The grounder must be thread-safe (every backend in core/grounding is).
#ifndef SYMBOLIZER_SERVER_GROUNDING_GROUNDING_SERVICE_H_
#define SYMBOLIZER_SERVER_GROUNDING_GROUNDING_SERVICE_H_

#include "core/grounding/grounder.h"
#include "server/common/metrics.h"
#include "symbolizer/v1/grounding.grpc.pb.h"

namespace symbolizer::server {

inline constexpr char kGroundingServiceName[] = "symbolizer.v1.GroundingService";

class GroundingServiceImpl final : public v1::GroundingService::Service {
 public:
  // Borrows `grounder`, which must outlive the service. Counts VLM usage in `metrics`.
  GroundingServiceImpl(Grounder& grounder, Metrics& metrics)
      : grounder_(grounder), metrics_(metrics) {}

  grpc::Status GroundObjects(grpc::ServerContext* context, const v1::GroundObjectsRequest* request,
                             v1::GroundObjectsResponse* response) override;
  grpc::Status GroundPredicates(grpc::ServerContext* context,
                                const v1::GroundPredicatesRequest* request,
                                v1::GroundPredicatesResponse* response) override;
  grpc::Status GroundState(grpc::ServerContext* context, const v1::GroundStateRequest* request,
                           v1::GroundStateResponse* response) override;
  grpc::Status GroundGoal(grpc::ServerContext* context, const v1::GroundGoalRequest* request,
                          v1::GroundGoalResponse* response) override;
  grpc::Status PredictSuccessor(grpc::ServerContext* context,
                                const v1::PredictSuccessorRequest* request,
                                v1::PredictSuccessorResponse* response) override;

 private:
  Grounder& grounder_;
  GrounderMetrics metrics_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_GROUNDING_GROUNDING_SERVICE_H_

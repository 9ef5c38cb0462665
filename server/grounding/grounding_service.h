// GroundingServiceImpl: the GroundingService RPCs over one core Grounder (oracle, noisy or VLM,
// chosen when the server starts). A thin adapter: convert, bridge the deadline, call the
// grounder, ToGrpcStatus. The grounder must be thread-safe (every backend in core/grounding is).
// Describe answers from a describer: the grounder's own settings in symbolizer-grounder, the
// upstream grounder's Describe in a planner that proxies the service.
#ifndef SYMBOLIZER_SERVER_GROUNDING_GROUNDING_SERVICE_H_
#define SYMBOLIZER_SERVER_GROUNDING_GROUNDING_SERVICE_H_

#include <functional>
#include <utility>

#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"
#include "server/common/metrics.h"
#include "symbolizer/v1/grounding.grpc.pb.h"

namespace symbolizer::server {

inline constexpr char kGroundingServiceName[] = "symbolizer.v1.GroundingService";

// What Describe answers, asked per call (a proxy's upstream may change or be down).
using GrounderDescriber = std::function<absl::StatusOr<GrounderDescription>(const Deadline&)>;

// A describer that always gives `description` (a grounder built in this process).
inline GrounderDescriber DescribedAs(GrounderDescription description) {
  return [description = std::move(description)](const Deadline&) { return description; };
}

class GroundingServiceImpl final : public v1::GroundingService::Service {
 public:
  // Borrows `grounder`, which must outlive the service. Counts VLM usage in `metrics`.
  GroundingServiceImpl(Grounder& grounder, Metrics& metrics, GrounderDescriber describe)
      : grounder_(grounder), metrics_(metrics), describe_(std::move(describe)) {}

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
  grpc::Status Describe(grpc::ServerContext* context, const v1::DescribeGrounderRequest* request,
                        v1::DescribeGrounderResponse* response) override;

 private:
  Grounder& grounder_;
  GrounderMetrics metrics_;
  const GrounderDescriber describe_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_GROUNDING_GROUNDING_SERVICE_H_

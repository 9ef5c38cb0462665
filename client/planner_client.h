// PlannerClient: the PlannerService RPCs as typed calls returning StatusOr: Plan (unary),
// PlanStream (progress callback, then the result) and ListEngines. Thread-safe.
#ifndef SYMBOLIZER_CLIENT_PLANNER_CLIENT_H_
#define SYMBOLIZER_CLIENT_PLANNER_CLIENT_H_

#include <functional>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/planner/planner.h"
#include "core/search/search.h"
#include "symbolizer/v1/planner.grpc.pb.h"

namespace symbolizer::client {

class PlannerClient {
 public:
  explicit PlannerClient(std::shared_ptr<grpc::Channel> channel);
  explicit PlannerClient(std::unique_ptr<v1::PlannerService::StubInterface> stub);

  // Wire-level calls, for callers that build requests themselves.
  absl::StatusOr<v1::PlanResponse> Plan(const v1::PlanRequest& request, const CallContext& call);
  // `on_progress` (may be empty) runs on the calling thread for every progress event.
  absl::StatusOr<v1::PlanResponse> PlanStream(
      const v1::PlanRequest& request, const CallContext& call,
      const std::function<void(const SearchProgress&)>& on_progress);

  // Core-typed calls.
  absl::StatusOr<PlanResult> Plan(const PlanRequest& request, const Budget& budget,
                                  const CallContext& call);
  absl::StatusOr<std::vector<EngineInfo>> ListEngines(const CallContext& call);

 private:
  std::unique_ptr<v1::PlannerService::StubInterface> stub_;
};

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_PLANNER_CLIENT_H_

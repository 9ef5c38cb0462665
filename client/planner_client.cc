#include "client/planner_client.h"

#include "client/channel.h"
#include "core/util/status_macros.h"
#include "proto/convert/convert.h"

namespace symbolizer::client {

PlannerClient::PlannerClient(std::shared_ptr<grpc::Channel> channel)
    : stub_(v1::PlannerService::NewStub(std::move(channel))) {}

PlannerClient::PlannerClient(std::unique_ptr<v1::PlannerService::StubInterface> stub)
    : stub_(std::move(stub)) {}

absl::StatusOr<v1::PlanResponse> PlannerClient::Plan(const v1::PlanRequest& request,
                                                     const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::PlanResponse response;
  SYM_RETURN_IF_ERROR(FromGrpcStatus(stub_->Plan(&context, request, &response), "Plan"));
  return response;
}

absl::StatusOr<v1::PlanResponse> PlannerClient::PlanStream(
    const v1::PlanRequest& request, const CallContext& call,
    const std::function<void(const SearchProgress&)>& on_progress) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  std::unique_ptr<grpc::ClientReaderInterface<v1::PlanStreamResponse>> reader =
      stub_->PlanStream(&context, request);
  v1::PlanStreamResponse event;
  std::optional<v1::PlanResponse> result;
  while (reader->Read(&event)) {
    if (event.has_progress()) {
      if (on_progress) on_progress(convert::FromProto(event.progress()));
    } else if (event.has_result()) {
      result = std::move(*event.mutable_result());
    }
  }
  SYM_RETURN_IF_ERROR(FromGrpcStatus(reader->Finish(), "PlanStream"));
  if (!result) return absl::InternalError("PlanStream: the stream ended without a result");
  return *std::move(result);
}

absl::StatusOr<PlanResult> PlannerClient::Plan(const PlanRequest& request, const Budget& budget,
                                               const CallContext& call) {
  v1::PlanRequest wire;
  convert::ToProto(request, budget, &wire);
  SYM_ASSIGN_OR_RETURN(v1::PlanResponse response, Plan(wire, call));
  return convert::FromProto(response);
}

absl::StatusOr<std::vector<EngineInfo>> PlannerClient::ListEngines(const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::ListEnginesResponse response;
  SYM_RETURN_IF_ERROR(FromGrpcStatus(
      stub_->ListEngines(&context, v1::ListEnginesRequest(), &response), "ListEngines"));
  std::vector<EngineInfo> out;
  for (const v1::EngineInfo& e : response.engines()) {
    out.push_back({e.name(), e.description(), convert::FromProtoList<OptionSpec>(e.options())});
  }
  return out;
}

}  // namespace symbolizer::client

#include "client/simulator_client.h"

#include "client/channel.h"
#include "core/util/status_macros.h"
#include "proto/convert/convert.h"

namespace symbolizer::client {

SimulatorClient::SimulatorClient(std::shared_ptr<grpc::Channel> channel)
    : stub_(v1::SimulatorService::NewStub(std::move(channel))) {}

SimulatorClient::SimulatorClient(std::unique_ptr<v1::SimulatorService::StubInterface> stub)
    : stub_(std::move(stub)) {}

absl::StatusOr<std::vector<WorldDescription>> SimulatorClient::ListWorlds(const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::ListWorldsResponse response;
  SYM_RETURN_IF_ERROR(FromGrpcStatus(
      stub_->ListWorlds(&context, v1::ListWorldsRequest(), &response), "ListWorlds"));
  std::vector<WorldDescription> out;
  for (const v1::WorldInfo& w : response.worlds()) {
    out.push_back({w.name(), w.description(), convert::FromProtoList<OptionSpec>(w.options()),
                   w.domain_pddl()});
  }
  return out;
}

absl::StatusOr<ResetResult> SimulatorClient::Reset(const TaskSpec& spec, bool render,
                                                   const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::ResetRequest request;
  convert::ToProto(spec, request.mutable_spec());
  request.set_render(render);
  v1::ResetResponse response;
  SYM_RETURN_IF_ERROR(FromGrpcStatus(stub_->Reset(&context, request, &response), "Reset"));
  ResetResult result;
  SYM_ASSIGN_OR_RETURN(result.info, convert::FromProto(response.info()));
  if (response.has_observation()) result.observation = convert::FromProto(response.observation());
  result.completed_problem_pddl = response.completed_problem_pddl();
  return result;
}

namespace {

// Sends `request` by task key alone when there is one, and once more with the spec if the server
// does not know the key.
template <typename Request, typename Response, typename Send>
absl::Status SendByKey(const TaskSpec& spec, absl::string_view task_key, const CallContext& call,
                       Request& request, Response& response, const char* method, Send send) {
  if (task_key.empty()) {
    convert::ToProto(spec, request.mutable_spec());
  } else {
    request.set_task_key(std::string(task_key));
  }
  for (;;) {
    grpc::ClientContext context;
    SetCallContext(context, call);
    absl::Status status = FromGrpcStatus(send(&context, request, &response), method);
    if (status.code() != absl::StatusCode::kFailedPrecondition || request.has_spec()) {
      return status;
    }
    convert::ToProto(spec, request.mutable_spec());
    response.Clear();
  }
}

}  // namespace

absl::StatusOr<std::optional<State>> SimulatorClient::Step(const TaskSpec& spec, const State& state,
                                                           ActionId action, const CallContext& call,
                                                           absl::string_view task_key) {
  v1::StepRequest request;
  convert::ToProto(state.view(), request.mutable_state());
  request.set_action_id(action);
  v1::StepResponse response;
  SYM_RETURN_IF_ERROR(SendByKey(spec, task_key, call, request, response, "Step",
                                [this](grpc::ClientContext* c, const v1::StepRequest& q,
                                       v1::StepResponse* r) { return stub_->Step(c, q, r); }));
  if (!response.applicable()) return std::optional<State>();
  SYM_ASSIGN_OR_RETURN(State next, convert::FromProto(response.next(), state.bits.size()));
  return std::optional<State>(std::move(next));
}

absl::Status SimulatorClient::FillExpandStates(absl::Span<const StateView> states,
                                               size_t words_per_state, v1::ExpandRequest& request) {
  request.set_num_states(static_cast<uint32_t>(states.size()));
  std::string* bits = request.mutable_bits();
  bits->clear();
  bits->reserve(states.size() * words_per_state * 8);
  bool any_snapshot = false;
  for (const StateView& s : states) {
    if (s.bits.size() != words_per_state) {
      return absl::InvalidArgumentError("expand: a state has the wrong number of words");
    }
    convert::AppendBits(s.bits, bits);
    any_snapshot = any_snapshot || !s.snapshot.empty();
  }
  request.clear_snapshots();
  if (any_snapshot) {
    for (const StateView& s : states) request.add_snapshots(std::string(s.snapshot));
  }
  return absl::OkStatus();
}

absl::Status SimulatorClient::Expand(const TaskSpec& spec, absl::Span<const StateView> states,
                                     const convert::TaskBounds& task, const CallContext& call,
                                     ExpandResult& out, absl::string_view task_key) {
  v1::ExpandRequest request;
  SYM_RETURN_IF_ERROR(FillExpandStates(states, task.words_per_state(), request));
  v1::ExpandResponse response;
  SYM_RETURN_IF_ERROR(SendByKey(spec, task_key, call, request, response, "Expand",
                                [this](grpc::ClientContext* c, const v1::ExpandRequest& q,
                                       v1::ExpandResponse* r) { return stub_->Expand(c, q, r); }));
  return convert::FromProto(response, states.size(), task, out);
}

std::unique_ptr<grpc::ClientAsyncResponseReaderInterface<v1::ExpandResponse>>
SimulatorClient::StartExpand(grpc::ClientContext* context, const v1::ExpandRequest& request,
                             grpc::CompletionQueue* cq) {
  return stub_->AsyncExpand(context, request, cq);
}

absl::StatusOr<Observation> SimulatorClient::Render(const TaskSpec& spec, const State& state,
                                                    const RenderSettings& settings,
                                                    const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::RenderRequest request;
  convert::ToProto(spec, request.mutable_spec());
  convert::ToProto(state.view(), request.mutable_state());
  request.mutable_options()->set_width(settings.width);
  request.mutable_options()->set_height(settings.height);
  request.mutable_options()->set_format(settings.format);
  v1::RenderResponse response;
  SYM_RETURN_IF_ERROR(FromGrpcStatus(stub_->Render(&context, request, &response), "Render"));
  return convert::FromProto(response.observation());
}

absl::StatusOr<std::vector<Atom>> SimulatorClient::GroundTruth(const TaskSpec& spec,
                                                               const State& state,
                                                               const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::GroundTruthRequest request;
  convert::ToProto(spec, request.mutable_spec());
  convert::ToProto(state.view(), request.mutable_state());
  v1::GroundTruthResponse response;
  SYM_RETURN_IF_ERROR(
      FromGrpcStatus(stub_->GroundTruth(&context, request, &response), "GroundTruth"));
  return convert::AtomsFromProto(response.atoms());
}

}  // namespace symbolizer::client

// SimulatorClient: the SimulatorService RPCs as typed calls over core value types, returning
// StatusOr. Thread-safe (a stub may be shared by many threads). Step and Expand may name the task
// by its content key (convert::TaskKey): the spec then travels only when the server does not
// know the key (it answers FAILED_PRECONDITION and the call is resent once with the spec).
#ifndef SYMBOLIZER_CLIENT_SIMULATOR_CLIENT_H_
#define SYMBOLIZER_CLIENT_SIMULATOR_CLIENT_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/registry/options.h"
#include "core/successor/simulator_port.h"
#include "proto/convert/convert.h"
#include "symbolizer/v1/simulator.grpc.pb.h"

namespace symbolizer::client {

struct WorldDescription {
  std::string name;
  std::string description;
  OptionSchema options;
  std::string domain_pddl;  // the built-in domain; empty when the world has none
};

struct RenderSettings {
  int width = 0;
  int height = 0;
  std::string format = "png";
};

class SimulatorClient {
 public:
  explicit SimulatorClient(std::shared_ptr<grpc::Channel> channel);
  // For tests: any stub (e.g. a MockSimulatorServiceStub).
  explicit SimulatorClient(std::unique_ptr<v1::SimulatorService::StubInterface> stub);

  absl::StatusOr<std::vector<WorldDescription>> ListWorlds(const CallContext& call);
  absl::StatusOr<ResetResult> Reset(const TaskSpec& spec, bool render, const CallContext& call);
  // nullopt when the action is not applicable. With a `task_key`, the spec is sent only if the
  // server asks for it.
  absl::StatusOr<std::optional<State>> Step(const TaskSpec& spec, const State& state,
                                            ActionId action, const CallContext& call,
                                            absl::string_view task_key = {});
  // One Expand RPC for all `states` (states of `task`), whose reply is checked against `task`
  // (convert::AppendFromProto). Fills `out`. With a `task_key`, as for Step.
  absl::Status Expand(const TaskSpec& spec, absl::Span<const StateView> states,
                      const convert::TaskBounds& task, const CallContext& call, ExpandResult& out,
                      absl::string_view task_key = {});
  // The parents part of an Expand request: num_states, packed bits, snapshots (if any state has
  // one). INVALID_ARGUMENT for a state that is not `words_per_state` words.
  static absl::Status FillExpandStates(absl::Span<const StateView> states, size_t words_per_state,
                                       v1::ExpandRequest& request);
  // Starts one Expand RPC on `cq` without waiting (call Finish on the reader, then poll `cq`
  // from the calling thread: no thread hand-off per call). `context` must outlive the call.
  std::unique_ptr<grpc::ClientAsyncResponseReaderInterface<v1::ExpandResponse>> StartExpand(
      grpc::ClientContext* context, const v1::ExpandRequest& request, grpc::CompletionQueue* cq);
  absl::StatusOr<Observation> Render(const TaskSpec& spec, const State& state,
                                     const RenderSettings& settings, const CallContext& call);
  absl::StatusOr<std::vector<Atom>> GroundTruth(const TaskSpec& spec, const State& state,
                                                const CallContext& call);

 private:
  std::unique_ptr<v1::SimulatorService::StubInterface> stub_;
};

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_SIMULATOR_CLIENT_H_

#include "client/remote_simulator.h"

#include "absl/strings/str_cat.h"
#include "client/channel.h"
#include "core/util/status_macros.h"

namespace symbolizer::client {
namespace {

class RemoteSuccessorGenerator : public SuccessorGenerator {
 public:
  RemoteSuccessorGenerator(RemoteSimulator& simulator, TaskSpec spec, size_t words_per_state,
                           size_t num_actions, size_t batch, Deadline deadline,
                           const CancellationFlag* cancel)
      : simulator_(simulator),
        spec_(std::move(spec)),
        words_per_state_(words_per_state),
        num_actions_(num_actions),
        batch_(batch),
        deadline_(deadline),
        cancel_(cancel) {}

  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) override {
    if (cancel_ != nullptr && cancel_->cancelled()) {
      return absl::CancelledError("expand: the search was cancelled");
    }
    if (deadline_.Expired()) return absl::DeadlineExceededError("expand: deadline passed");
    return simulator_.NextClient().Expand(spec_, states, words_per_state_, num_actions_,
                                          deadline_, out);
  }
  size_t preferred_batch() const override { return batch_; }

 private:
  RemoteSimulator& simulator_;
  const TaskSpec spec_;
  const size_t words_per_state_;
  const size_t num_actions_;
  const size_t batch_;
  const Deadline deadline_;
  const CancellationFlag* const cancel_;
};

}  // namespace

absl::StatusOr<std::unique_ptr<RemoteSimulator>> RemoteSimulator::Create(
    std::vector<std::shared_ptr<grpc::Channel>> channels, RemoteSimulatorOptions options) {
  if (channels.empty()) return absl::InvalidArgumentError("no simulator address given");
  std::vector<std::unique_ptr<SimulatorClient>> clients;
  for (auto& channel : channels) {
    if (channel == nullptr) return absl::InvalidArgumentError("null simulator channel");
    clients.push_back(std::make_unique<SimulatorClient>(std::move(channel)));
  }
  if (options.batch_size == 0) options.batch_size = 1;
  return std::make_unique<RemoteSimulator>(std::move(clients), options);
}

absl::StatusOr<std::unique_ptr<RemoteSimulator>> RemoteSimulator::Connect(
    const std::vector<std::string>& addresses, RemoteSimulatorOptions options) {
  std::vector<std::shared_ptr<grpc::Channel>> channels;
  for (const std::string& a : addresses) {
    if (a.empty()) return absl::InvalidArgumentError("empty simulator address");
    channels.push_back(MakeChannel(a));
  }
  return Create(std::move(channels), options);
}

RemoteSimulator::RemoteSimulator(std::vector<std::unique_ptr<SimulatorClient>> clients,
                                 RemoteSimulatorOptions options)
    : options_(options), clients_(std::move(clients)) {}

SimulatorClient& RemoteSimulator::NextClient() {
  return *clients_[next_.fetch_add(1, std::memory_order_relaxed) % clients_.size()];
}

void RemoteSimulator::Remember(const TaskSpec& spec, const TaskInfo& info) {
  absl::MutexLock lock(&mu_);
  if (shapes_.size() >= options_.info_cache_capacity) shapes_.clear();
  shapes_[spec.Fingerprint()] = TaskShape{spec, info.words_per_state(), info.actions.size()};
}

absl::StatusOr<RemoteSimulator::TaskShape> RemoteSimulator::ShapeOf(const TaskSpec& spec,
                                                                    const Deadline& deadline) {
  {
    absl::MutexLock lock(&mu_);
    auto it = shapes_.find(spec.Fingerprint());
    if (it != shapes_.end() && it->second.spec == spec) return it->second;
  }
  SYM_ASSIGN_OR_RETURN(ResetResult reset, Reset(spec, false, deadline));
  return TaskShape{spec, reset.info.words_per_state(), reset.info.actions.size()};
}

absl::StatusOr<ResetResult> RemoteSimulator::Reset(const TaskSpec& spec, bool render,
                                                   const Deadline& deadline) {
  SYM_ASSIGN_OR_RETURN(ResetResult result, NextClient().Reset(spec, render, deadline));
  Remember(spec, result.info);
  return result;
}

absl::StatusOr<std::unique_ptr<SuccessorGenerator>> RemoteSimulator::Successors(
    const TaskSpec& spec, const Deadline& deadline, const CancellationFlag* cancel) {
  SYM_ASSIGN_OR_RETURN(TaskShape shape, ShapeOf(spec, deadline));
  return std::unique_ptr<SuccessorGenerator>(std::make_unique<RemoteSuccessorGenerator>(
      *this, spec, shape.words_per_state, shape.num_actions, options_.batch_size, deadline,
      cancel));
}

absl::StatusOr<std::optional<State>> RemoteSimulator::Step(const TaskSpec& spec,
                                                           const State& state, ActionId action,
                                                           const Deadline& deadline) {
  return NextClient().Step(spec, state, action, deadline);
}

absl::StatusOr<Observation> RemoteSimulator::Render(const TaskSpec& spec, const State& state,
                                                    const Deadline& deadline) {
  return NextClient().Render(spec, state, RenderSettings{}, deadline);
}

}  // namespace symbolizer::client

// RemoteSimulator: core's SimulatorPort over one or more SimulatorService replicas. Reset, Step
// and Render go to one replica (round robin); the SuccessorGenerator it hands out sends one
// batched Expand RPC per call, rotating over the replicas, so a search never sees the transport.
// Replicas are stateless, so any of them can serve any call. Thread-safe.
#ifndef SYMBOLIZER_CLIENT_REMOTE_SIMULATOR_H_
#define SYMBOLIZER_CLIENT_REMOTE_SIMULATOR_H_

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"
#include "client/simulator_client.h"
#include "core/planner/simulator_port.h"

namespace symbolizer::client {

struct RemoteSimulatorOptions {
  // States per Expand RPC that searches are asked to send (SuccessorGenerator::preferred_batch).
  size_t batch_size = 64;
  // Compiled-task descriptions kept (atom/action counts for checking replies).
  size_t info_cache_capacity = 256;
};

class RemoteSimulator : public SimulatorPort {
 public:
  // INVALID_ARGUMENT without channels.
  static absl::StatusOr<std::unique_ptr<RemoteSimulator>> Create(
      std::vector<std::shared_ptr<grpc::Channel>> channels, RemoteSimulatorOptions options = {});
  // One channel per address (HOST:PORT or a gRPC target URI).
  static absl::StatusOr<std::unique_ptr<RemoteSimulator>> Connect(
      const std::vector<std::string>& addresses, RemoteSimulatorOptions options = {});

  absl::StatusOr<ResetResult> Reset(const TaskSpec& spec, bool render,
                                    const Deadline& deadline) override;
  absl::StatusOr<std::unique_ptr<SuccessorGenerator>> Successors(
      const TaskSpec& spec, const Deadline& deadline, const CancellationFlag* cancel) override;
  absl::StatusOr<std::optional<State>> Step(const TaskSpec& spec, const State& state,
                                            ActionId action, const Deadline& deadline) override;
  absl::StatusOr<Observation> Render(const TaskSpec& spec, const State& state,
                                     const Deadline& deadline) override;

  // Prefer Create/Connect, which check the arguments. `clients` must not be empty.
  RemoteSimulator(std::vector<std::unique_ptr<SimulatorClient>> clients,
                  RemoteSimulatorOptions options);

  size_t num_replicas() const { return clients_.size(); }
  // The replica the next call goes to.
  SimulatorClient& NextClient();

 private:
  struct TaskShape {
    TaskSpec spec;
    size_t words_per_state = 0;
    size_t num_actions = 0;
  };
  // The task's shape, from the cache or by a Reset.
  absl::StatusOr<TaskShape> ShapeOf(const TaskSpec& spec, const Deadline& deadline);
  void Remember(const TaskSpec& spec, const TaskInfo& info);

  RemoteSimulatorOptions options_;
  std::vector<std::unique_ptr<SimulatorClient>> clients_;
  std::atomic<size_t> next_{0};
  absl::Mutex mu_;
  absl::flat_hash_map<uint64_t, TaskShape> shapes_ ABSL_GUARDED_BY(mu_);
};

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_REMOTE_SIMULATOR_H_

// SimulatorServiceImpl: the SimulatorService RPCs over an in-process sim::Simulator. A thin
// adapter (convert, call the simulator, ToGrpcStatus); it keeps no per-client state, so replicas
// are interchangeable. Expand is the planner's hot path and avoids per-state messages; Expand and
// Step may name their task by its content key (ExpandRequest.task_key), which this service maps
// to the compiled task (LRU) so the spec need not travel with every call.
#ifndef SYMBOLIZER_SERVER_SIMULATOR_SIMULATOR_SERVICE_H_
#define SYMBOLIZER_SERVER_SIMULATOR_SIMULATOR_SERVICE_H_

#include <memory>
#include <string>

#include "absl/synchronization/mutex.h"
#include "core/util/lru_cache.h"
#include "server/common/metrics.h"
#include "sim/simulator.h"
#include "symbolizer/v1/simulator.grpc.pb.h"

namespace symbolizer::server {

inline constexpr char kSimulatorServiceName[] = "symbolizer.v1.SimulatorService";

// What one call may ask of the service, checked before (or, for successors, while) the work is
// done; a call beyond a limit fails with RESOURCE_EXHAUSTED naming the limit's flag. The task's
// own size and compile time are bounded by sim::Simulator (TaskLimits, max_compile_time).
struct SimulatorLimits {
  // Parent states of one Expand call (--max_expand_states).
  uint32_t max_expand_states = 65'536;
  // Successors one Expand reply may carry (--max_expand_successors).
  size_t max_expand_successors = 1'000'000;
  // Bytes one Expand reply may have (--max_expand_reply_bytes).
  size_t max_expand_reply_bytes = size_t{64} << 20;
  // Bytes of a task spec's domain, problem and options together (--max_spec_bytes).
  size_t max_spec_bytes = kMaxSpecBytes;
};

class SimulatorServiceImpl final : public v1::SimulatorService::Service {
 public:
  // Borrows `simulator`, which must outlive the service. Remembers the compiled tasks of up to
  // `key_capacity` task keys (least recently used out). Counts Expand batches in `metrics`.
  SimulatorServiceImpl(sim::Simulator& simulator, Metrics& metrics, size_t key_capacity = 64,
                       SimulatorLimits limits = {})
      : simulator_(simulator),
        metrics_(metrics),
        limits_(limits),
        keys_(key_capacity < 1 ? 1 : key_capacity) {}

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

  // The task a request names by `spec` and/or `task_key` (see ExpandRequest.task_key):
  // FAILED_PRECONDITION for a key this replica does not know and no spec, INVALID_ARGUMENT for a
  // key that does not match the spec or a request that names no task.
  absl::StatusOr<std::shared_ptr<const sim::WorldTask>> TaskFor(const v1::TaskSpec& spec,
                                                                const std::string& task_key,
                                                                const StopToken& stop = {});

 private:
  // INVALID_ARGUMENT without a world, RESOURCE_EXHAUSTED beyond max_spec_bytes.
  absl::Status CheckSpec(const v1::TaskSpec& spec) const;
  // The compiled task of `spec` (checked, compiled under `stop`).
  absl::StatusOr<std::shared_ptr<const sim::WorldTask>> TaskOf(const v1::TaskSpec& spec,
                                                               const StopToken& stop);

  std::shared_ptr<const sim::WorldTask> FindKey(const std::string& key);
  void RememberKey(const std::string& key, std::shared_ptr<const sim::WorldTask> task);

  sim::Simulator& simulator_;
  SimulatorMetrics metrics_;
  const SimulatorLimits limits_;
  absl::Mutex mu_;
  LruCache<std::string, std::shared_ptr<const sim::WorldTask>> keys_ ABSL_GUARDED_BY(mu_);
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_SIMULATOR_SIMULATOR_SERVICE_H_

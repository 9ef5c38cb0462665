// SimulatorServiceImpl: the SimulatorService RPCs over an in-process sim::Simulator. A thin
// adapter (convert, call the simulator, ToGrpcStatus); it keeps no per-client state, so replicas
// are interchangeable. Expand is the planner's hot path and avoids per-state messages; Expand and
// Step may name their task by its content key (ExpandRequest.task_key), which this service maps
// to the compiled task (LRU) so the spec need not travel with every call.
//
// The methods are on gRPC's callback API. An Expand batch of a task this replica knows by its
// key, whose measured cost per state puts the whole batch under kInlineExpandBudgetSeconds, runs
// on the gRPC thread that received it: on loopback, handing it to another thread costs as much as
// a Hanoi batch's whole work (and the synchronous server started ~4 threads a call). Every other
// call (a first batch, one that compiles its task, a physics world's, Reset, Step, Render,
// GroundTruth) goes to a pool of workers, one per core, so slow work never holds a gRPC thread.
#ifndef SYMBOLIZER_SERVER_SIMULATOR_SIMULATOR_SERVICE_H_
#define SYMBOLIZER_SERVER_SIMULATOR_SIMULATOR_SERVICE_H_

#include <atomic>
#include <memory>
#include <string>

#include "absl/synchronization/mutex.h"
#include "core/util/lru_cache.h"
#include "server/common/metrics.h"
#include "server/common/worker_pool.h"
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
  // Calls waiting for a worker (--max_queued_calls); more are RESOURCE_EXHAUSTED.
  int max_queued_calls = 1024;
  // Worker threads for the calls that do not run on gRPC's threads (--workers); 0: one per core.
  int workers = 0;
};

// Longest an Expand batch may be expected to take and still run on the gRPC thread.
inline constexpr double kInlineExpandBudgetSeconds = 1e-3;

class SimulatorServiceImpl final : public v1::SimulatorService::CallbackService {
 public:
  // Borrows `simulator`, which must outlive the service. Remembers the compiled tasks of up to
  // `key_capacity` task keys (least recently used out). Counts Expand batches in `metrics`.
  SimulatorServiceImpl(sim::Simulator& simulator, Metrics& metrics, size_t key_capacity = 64,
                       SimulatorLimits limits = {});

  using Context = grpc::CallbackServerContext;
  grpc::ServerUnaryReactor* ListWorlds(Context* context, const v1::ListWorldsRequest* request,
                                       v1::ListWorldsResponse* response) override;
  grpc::ServerUnaryReactor* Reset(Context* context, const v1::ResetRequest* request,
                                  v1::ResetResponse* response) override;
  grpc::ServerUnaryReactor* Step(Context* context, const v1::StepRequest* request,
                                 v1::StepResponse* response) override;
  grpc::ServerUnaryReactor* Expand(Context* context, const v1::ExpandRequest* request,
                                   v1::ExpandResponse* response) override;
  grpc::ServerUnaryReactor* Render(Context* context, const v1::RenderRequest* request,
                                   v1::RenderResponse* response) override;
  grpc::ServerUnaryReactor* GroundTruth(Context* context, const v1::GroundTruthRequest* request,
                                        v1::GroundTruthResponse* response) override;

  // A compiled task named by its key, and what its Expand batches have cost here.
  struct KnownTask {
    explicit KnownTask(std::shared_ptr<const sim::WorldTask> t) : task(std::move(t)) {}
    const std::shared_ptr<const sim::WorldTask> task;
    // Moving average of seconds per parent state; negative until the first batch.
    std::atomic<double> seconds_per_state{-1};
  };

  // The task a request names by `spec` and/or `task_key` (see ExpandRequest.task_key):
  // FAILED_PRECONDITION for a key this replica does not know and no spec, INVALID_ARGUMENT for a
  // key that does not match the spec or a request that names no task. `known` gets the key's
  // entry when there is a key.
  absl::StatusOr<std::shared_ptr<const sim::WorldTask>> TaskFor(
      const v1::TaskSpec& spec, const std::string& task_key, const StopToken& stop = {},
      std::shared_ptr<KnownTask>* known = nullptr);

 private:
  // Finishes the call with what `work` returns, run on a worker; RESOURCE_EXHAUSTED when
  // max_queued_calls wait already.
  template <typename Work>
  grpc::ServerUnaryReactor* OnWorker(Context* context, Work work);

  // The calls' work.
  grpc::Status RunReset(Context& context, const v1::ResetRequest& request,
                        v1::ResetResponse& response);
  grpc::Status RunStep(Context& context, const v1::StepRequest& request,
                       v1::StepResponse& response);
  // Task lookup, expansion, cost bookkeeping; `known` when the caller has looked the key up.
  grpc::Status RunExpand(Context& context, const v1::ExpandRequest& request,
                         std::shared_ptr<KnownTask> known, v1::ExpandResponse& response);
  grpc::Status RunRender(Context& context, const v1::RenderRequest& request,
                         v1::RenderResponse& response);
  grpc::Status RunGroundTruth(Context& context, const v1::GroundTruthRequest& request,
                              v1::GroundTruthResponse& response);

  // INVALID_ARGUMENT without a world, RESOURCE_EXHAUSTED beyond max_spec_bytes.
  absl::Status CheckSpec(const v1::TaskSpec& spec) const;
  // The compiled task of `spec` (checked, compiled under `stop`).
  absl::StatusOr<std::shared_ptr<const sim::WorldTask>> TaskOf(const v1::TaskSpec& spec,
                                                               const StopToken& stop);

  std::shared_ptr<KnownTask> FindKey(const std::string& key);
  std::shared_ptr<KnownTask> RememberKey(const std::string& key,
                                         std::shared_ptr<const sim::WorldTask> task);

  sim::Simulator& simulator_;
  SimulatorMetrics metrics_;
  const SimulatorLimits limits_;
  absl::Mutex mu_;
  LruCache<std::string, std::shared_ptr<KnownTask>> keys_ ABSL_GUARDED_BY(mu_);
  // Last member: destroyed first, so the calls it still holds finish before the rest goes.
  WorkerPool workers_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_SIMULATOR_SIMULATOR_SERVICE_H_

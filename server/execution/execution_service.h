// ExecutionServiceImpl: the ExecutionService over core/execution's Session. One
// bidirectional stream is one session; each message is handled on a bounded
// worker pool (never on a gRPC thread), one at a time per session. Sessions are
// bounded in number (RESOURCE_EXHAUSTED beyond max_sessions) and in idle time:
// a session that waits for a request longer than idle_timeout is reaped with
// DEADLINE_EXCEEDED. Cancelling the call stops a running plan or replan.
// Metrics: symbolizer_execution_sessions_active, _sessions_total{status},
// _divergences_total, _replans_total.
#ifndef SYMBOLIZER_SERVER_EXECUTION_EXECUTION_SERVICE_H_
#define SYMBOLIZER_SERVER_EXECUTION_EXECUTION_SERVICE_H_

#include <memory>
#include <thread>

#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "core/grounding/grounder.h"
#include "core/successor/simulator_port.h"
#include "server/common/memory.h"
#include "server/common/metrics.h"
#include "server/common/worker_pool.h"
#include "symbolizer/v1/execution.grpc.pb.h"

namespace symbolizer::server {

inline constexpr char kExecutionServiceName[] = "symbolizer.v1.ExecutionService";

struct ExecutionServiceOptions {
  // Sessions open at once; more get RESOURCE_EXHAUSTED.
  int max_sessions = 64;
  // How long a session may wait for the controller's next request.
  absl::Duration idle_timeout = absl::Minutes(5);
  // Session messages (plans, groundings, replans) handled at once, and waiting.
  int max_concurrent_steps = 4;
  int max_queued_steps = 64;
  // Every search's memory bound (the first plan and each replan): the request's own, at most
  // this. -1: half of the memory this process may use over max_concurrent_steps; 0: none.
  int64_t max_plan_memory_bytes = -1;
  // The process's memory limit for admission control of new sessions and their messages
  // (MemoryAdmission): -1, the machine's or the container's; 0: none.
  int64_t max_memory_bytes = -1;
};

class ExecuteReactor;

// The stream is served raw (bytes in, bytes out) so that the service parses each request
// itself: a malformed message mid-stream is INVALID_ARGUMENT naming it, where gRPC's typed
// reactor reports it like the client's half-close.
class ExecutionServiceImpl final
    : public v1::ExecutionService::WithRawCallbackMethod_Execute<v1::ExecutionService::Service> {
 public:
  // Borrows the simulator and grounder, which must outlive the service and be thread-safe, and
  // counts sessions and their plans in `metrics`.
  ExecutionServiceImpl(SimulatorPort& simulator, Grounder& grounder, Metrics& metrics,
                       ExecutionServiceOptions options = {});
  // Destroy only after the server has shut down (every call finished).
  ~ExecutionServiceImpl() override;

  grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* Execute(
      grpc::CallbackServerContext* context) override;

  // Sessions open now.
  int active_sessions();

 private:
  friend class ExecuteReactor;
  void Release(ExecuteReactor* reactor, bool counted);
  void ReapIdle();

  SimulatorPort& simulator_;
  Grounder& grounder_;
  ExecutionMetrics metrics_;
  PlannerMetrics plan_metrics_;
  const ExecutionServiceOptions options_;
  const int64_t max_plan_memory_bytes_;  // resolved: 0 is none
  const MemoryAdmission admission_;
  absl::Mutex mu_;
  absl::flat_hash_map<ExecuteReactor*, std::shared_ptr<ExecuteReactor>> calls_ ABSL_GUARDED_BY(mu_);
  int active_ ABSL_GUARDED_BY(mu_) = 0;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  WorkerPool pool_;
  std::thread reaper_;  // started last, joined first
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_EXECUTION_EXECUTION_SERVICE_H_

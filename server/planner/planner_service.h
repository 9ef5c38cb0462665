// PlannerServiceImpl: the PlannerService RPCs over core's Planner, wired to a simulator port
// (normally a RemoteSimulator) and a grounder (normally a RemoteGrounder). Uses the callback API:
// each Plan runs on a bounded worker pool, off the gRPC threads; the call's deadline becomes the
// search's Deadline and cancelling the call (or the server shutting down) sets its
// CancellationFlag. When every worker is busy and the queue is full, Plan returns
// RESOURCE_EXHAUSTED.
#ifndef SYMBOLIZER_SERVER_PLANNER_PLANNER_SERVICE_H_
#define SYMBOLIZER_SERVER_PLANNER_PLANNER_SERVICE_H_

#include <functional>
#include <memory>

#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"
#include "core/grounding/grounder.h"
#include "core/successor/simulator_port.h"
#include "server/common/memory.h"
#include "server/common/metrics.h"
#include "server/common/worker_pool.h"
#include "symbolizer/v1/planner.grpc.pb.h"

namespace symbolizer::server {

inline constexpr char kPlannerServiceName[] = "symbolizer.v1.PlannerService";

struct PlannerServiceOptions {
  // Plans that run at once.
  int max_concurrent_plans = 4;
  // Plans that may wait for a worker; more get RESOURCE_EXHAUSTED.
  int max_queued_plans = 16;
  // Every plan's bound on its search's memory: the request's own max_memory_bytes, at most this.
  // -1: half of the memory this process may use over max_concurrent_plans; 0: none.
  int64_t max_plan_memory_bytes = -1;
  // Before each plan, on its worker: returns once the upstreams can serve it (waiting within
  // the plan's deadline) or the error the plan fails with. Empty: no wait.
  std::function<absl::Status(const Deadline&, const CancellationFlag*)> await_upstreams;
  // The process's memory limit for admission control (MemoryAdmission): -1, the machine's or
  // the container's; 0: none.
  int64_t max_memory_bytes = -1;
};

class PlannerServiceImpl final : public v1::PlannerService::CallbackService {
 public:
  // Borrows the simulator and grounder, which must outlive the service and be thread-safe, and
  // counts plans in `metrics`.
  PlannerServiceImpl(SimulatorPort& simulator, Grounder& grounder, Metrics& metrics,
                     PlannerServiceOptions options = {});
  // Destroy only after the server has shut down (every call finished).
  ~PlannerServiceImpl() override;

  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext* context,
                                 const v1::PlanRequest* request,
                                 v1::PlanResponse* response) override;
  grpc::ServerWriteReactor<v1::PlanStreamResponse>* PlanStream(
      grpc::CallbackServerContext* context, const v1::PlanRequest* request) override;
  grpc::ServerUnaryReactor* ListEngines(grpc::CallbackServerContext* context,
                                        const v1::ListEnginesRequest* request,
                                        v1::ListEnginesResponse* response) override;
  grpc::ServerUnaryReactor* Validate(grpc::CallbackServerContext* context,
                                     const v1::ValidateRequest* request,
                                     v1::ValidateResponse* response) override;

  // A reactor the service owns until gRPC reports it done. A worker running its plan holds a
  // second reference: gRPC may run OnDone on its own thread while the worker's Finish (or final
  // write) is still returning, so the reactor goes only once both are done with it.
  class Call {
   public:
    virtual ~Call() = default;
  };
  // Called by a reactor's OnDone: drops the service's reference.
  void Release(Call* call);

 private:
  template <typename T>
  std::shared_ptr<T> Track(std::shared_ptr<T> call);

  SimulatorPort& simulator_;
  Grounder& grounder_;
  PlannerMetrics metrics_;
  const std::function<absl::Status(const Deadline&, const CancellationFlag*)> await_upstreams_;
  const int64_t max_plan_memory_bytes_;  // resolved: 0 is none
  const MemoryAdmission admission_;
  absl::Mutex mu_;
  absl::flat_hash_map<Call*, std::shared_ptr<Call>> calls_ ABSL_GUARDED_BY(mu_);
  // Declared last: destroyed (joined) first, while everything it uses is alive.
  WorkerPool pool_;
};

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_PLANNER_PLANNER_SERVICE_H_

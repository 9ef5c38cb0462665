#include "server/planner/planner_service.h"

#include <optional>
#include <utility>

#include "core/execution/replay.h"
#include "core/planner/planner.h"
#include "core/search/search.h"
#include "core/util/deadline.h"
#include "core/util/status_macros.h"
#include "proto/convert/convert.h"
#include "proto/convert/execution_convert.h"
#include "server/common/deadline.h"
#include "server/common/memory.h"
#include "server/common/metrics.h"
#include "server/common/rpc_observer.h"
#include "server/common/status.h"

namespace symbolizer::server {
namespace {

// A world the request names but nobody has is a bad argument, whatever the simulator calls it.
absl::Status AsArgumentError(absl::Status status) {
  if (absl::IsNotFound(status)) return absl::InvalidArgumentError(status.message());
  return status;
}

// The whole pipeline for one request. Runs on a worker thread.
absl::StatusOr<PlanResult> RunPlan(
    SimulatorPort& simulator, Grounder& grounder, PlannerMetrics& metrics,
    const std::function<absl::Status(const Deadline&, const CancellationFlag*)>& await_upstreams,
    int64_t max_memory_bytes, const v1::PlanRequest& wire, const CallContext& call,
    const CancellationFlag* cancel, std::function<void(const SearchProgress&)> on_progress) {
  SYM_ASSIGN_OR_RETURN(PlanRequest request, convert::FromProto(wire));
  if (await_upstreams) SYM_RETURN_IF_ERROR(await_upstreams(call.deadline, cancel));
  SearchControl control;
  control.budget = convert::FromProto(wire.budget()).WithMemoryAtMost(max_memory_bytes);
  control.deadline = call.deadline;
  control.request_id = call.request_id;  // child calls carry this call's id
  control.cancel = cancel;
  control.on_progress = std::move(on_progress);
  Planner planner(simulator, grounder);
  absl::StatusOr<PlanResult> result = planner.Plan(request, control);
  if (result.ok()) {
    metrics.RecordPlan(SearchOutcomeName(result->outcome), result->stats.expanded,
                       result->stats.successor_calls);
  }
  if (!result.ok()) return AsArgumentError(result.status());
  return result;
}

absl::Status Overloaded() {
  return absl::ResourceExhaustedError("planner is at its limit of concurrent plans; retry later");
}

class PlanReactor final : public grpc::ServerUnaryReactor, public PlannerServiceImpl::Call {
 public:
  explicit PlanReactor(PlannerServiceImpl& service) : service_(service) {}
  CancellationFlag& cancel() { return cancel_; }
  void OnCancel() override { cancel_.Cancel(); }
  void OnDone() override { service_.Release(this); }

 private:
  PlannerServiceImpl& service_;
  CancellationFlag cancel_;
};

// Progress events and the final result share one write slot: gRPC allows one write in flight,
// so the newest progress replaces an unsent older one.
class PlanStreamReactor final : public grpc::ServerWriteReactor<v1::PlanStreamResponse>,
                                public PlannerServiceImpl::Call {
 public:
  explicit PlanStreamReactor(PlannerServiceImpl& service) : service_(service) {}
  CancellationFlag& cancel() { return cancel_; }

  // From the search thread.
  void Progress(const SearchProgress& progress) {
    Action action;
    {
      absl::MutexLock lock(&mu_);
      if (result_ready_) return;
      pending_progress_ = progress;
      action = Next();
    }
    Run(action);
  }
  // From the worker, once. The result and the decision what to do next are taken under one
  // lock: once result_ready_ is visible, a gRPC thread may finish the stream and OnDone delete
  // this object, so nothing here may touch it after the lock unless it is the one finishing.
  void Complete(absl::StatusOr<PlanResult> result) {
    Action action;
    {
      absl::MutexLock lock(&mu_);
      result_ready_ = true;
      // An unsent last progress event (the search's final counts) still goes out first.
      if (!result.ok()) pending_progress_.reset();
      if (result.ok()) {
        convert::ToProto(*result, final_.mutable_result());
      } else {
        final_status_ = ToGrpcStatus(result.status());
      }
      action = Next();
    }
    Run(action);
  }

  void OnWriteDone(bool ok) override {
    Action action;
    {
      absl::MutexLock lock(&mu_);
      writing_ = false;
      if (!ok) broken_ = true;
      action = Next();
    }
    Run(action);
  }
  void OnCancel() override { cancel_.Cancel(); }
  void OnDone() override { service_.Release(this); }

 private:
  struct Action {
    enum { kNothing, kWrite, kWriteAndFinish, kFinish } what = kNothing;
    grpc::Status status;
  };

  // The next write, or the finish, once the state allows it.
  Action Next() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    Action action;
    if (writing_ || finished_) return action;
    if (broken_) {
      if (!result_ready_) return action;  // the worker still uses the flag; finish when it is done
      finished_ = true;
      action.what = Action::kFinish;
      action.status = grpc::Status(grpc::StatusCode::CANCELLED, "stream broken");
    } else if (pending_progress_) {
      buffer_.Clear();
      convert::ToProto(*pending_progress_, buffer_.mutable_progress());
      pending_progress_.reset();
      writing_ = true;
      action.what = Action::kWrite;
    } else if (result_ready_) {
      finished_ = true;
      if (final_status_.ok()) {
        buffer_ = std::move(final_);
        action.what = Action::kWriteAndFinish;
      } else {
        action.what = Action::kFinish;
        action.status = final_status_;
      }
    }
    return action;
  }

  // Calls into gRPC without mu_ held; the last thing a caller does with this object.
  void Run(const Action& action) {
    switch (action.what) {
      case Action::kWrite:
        StartWrite(&buffer_);
        break;
      case Action::kWriteAndFinish:
        StartWriteAndFinish(&buffer_, grpc::WriteOptions(), grpc::Status::OK);
        break;
      case Action::kFinish:
        Finish(action.status);
        break;
      case Action::kNothing:
        break;
    }
  }

  PlannerServiceImpl& service_;
  CancellationFlag cancel_;
  absl::Mutex mu_;
  std::optional<SearchProgress> pending_progress_ ABSL_GUARDED_BY(mu_);
  bool result_ready_ ABSL_GUARDED_BY(mu_) = false;
  bool writing_ ABSL_GUARDED_BY(mu_) = false;
  bool broken_ ABSL_GUARDED_BY(mu_) = false;
  bool finished_ ABSL_GUARDED_BY(mu_) = false;
  v1::PlanStreamResponse final_ ABSL_GUARDED_BY(mu_);
  grpc::Status final_status_ ABSL_GUARDED_BY(mu_);
  // Only touched by the one write in flight.
  v1::PlanStreamResponse buffer_;
};

}  // namespace

PlannerServiceImpl::PlannerServiceImpl(SimulatorPort& simulator, Grounder& grounder,
                                       Metrics& metrics, PlannerServiceOptions options)
    : simulator_(simulator),
      grounder_(grounder),
      metrics_(metrics),
      await_upstreams_(std::move(options.await_upstreams)),
      max_plan_memory_bytes_(
          SearchMemoryBound(options.max_plan_memory_bytes, options.max_concurrent_plans)),
      admission_(options.max_memory_bytes),
      pool_(options.max_concurrent_plans, options.max_queued_plans) {}

PlannerServiceImpl::~PlannerServiceImpl() = default;

template <typename T>
std::shared_ptr<T> PlannerServiceImpl::Track(std::shared_ptr<T> call) {
  absl::MutexLock lock(&mu_);
  calls_.emplace(call.get(), call);
  return call;
}

void PlannerServiceImpl::Release(Call* call) {
  std::shared_ptr<Call> owned;
  {
    absl::MutexLock lock(&mu_);
    auto it = calls_.find(call);
    if (it == calls_.end()) return;
    owned = std::move(it->second);
    calls_.erase(it);
  }
  // `owned` is dropped here, outside the lock (the reactor goes now unless a worker holds it).
}

grpc::ServerUnaryReactor* PlannerServiceImpl::Plan(grpc::CallbackServerContext* context,
                                                   const v1::PlanRequest* request,
                                                   v1::PlanResponse* response) {
  std::shared_ptr<PlanReactor> reactor = Track(std::make_shared<PlanReactor>(*this));
  if (absl::Status full = admission_.Admit("a plan"); !full.ok()) {
    reactor->Finish(ToGrpcStatus(full));
    return reactor.get();
  }
  const bool queued =
      pool_.TrySubmit([this, reactor, request, response, call = CallContextOf(*context)] {
        absl::StatusOr<PlanResult> result =
            RunPlan(simulator_, grounder_, metrics_, await_upstreams_, max_plan_memory_bytes_,
                    *request, call, &reactor->cancel(), nullptr);
        if (result.ok()) convert::ToProto(*result, response);
        reactor->Finish(ToGrpcStatus(result.status()));
      });
  if (!queued) reactor->Finish(ToGrpcStatus(Overloaded()));
  return reactor.get();
}

grpc::ServerWriteReactor<v1::PlanStreamResponse>* PlannerServiceImpl::PlanStream(
    grpc::CallbackServerContext* context, const v1::PlanRequest* request) {
  std::shared_ptr<PlanStreamReactor> reactor = Track(std::make_shared<PlanStreamReactor>(*this));
  if (absl::Status full = admission_.Admit("a plan"); !full.ok()) {
    reactor->Complete(full);
    return reactor.get();
  }
  const bool queued = pool_.TrySubmit([this, reactor, request, call = CallContextOf(*context)] {
    PlanStreamReactor* r = reactor.get();  // alive while this job runs
    r->Complete(RunPlan(simulator_, grounder_, metrics_, await_upstreams_, max_plan_memory_bytes_,
                        *request, call, &r->cancel(),
                        [r](const SearchProgress& p) { r->Progress(p); }));
  });
  if (!queued) reactor->Complete(Overloaded());
  return reactor.get();
}

grpc::ServerUnaryReactor* PlannerServiceImpl::ListEngines(grpc::CallbackServerContext* context,
                                                          const v1::ListEnginesRequest*,
                                                          v1::ListEnginesResponse* response) {
  for (const EngineInfo& engine : symbolizer::ListEngines()) {
    v1::EngineInfo* e = response->add_engines();
    e->set_name(engine.name);
    e->set_description(engine.description);
    convert::ToProtoList(engine.options, e->mutable_options());
  }
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerUnaryReactor* PlannerServiceImpl::Validate(grpc::CallbackServerContext* context,
                                                       const v1::ValidateRequest* request,
                                                       v1::ValidateResponse* response) {
  std::shared_ptr<PlanReactor> reactor = Track(std::make_shared<PlanReactor>(*this));
  if (absl::Status full = admission_.Admit("a validation"); !full.ok()) {
    reactor->Finish(ToGrpcStatus(full));
    return reactor.get();
  }
  const bool queued =
      pool_.TrySubmit([this, reactor, request, response, call = CallContextOf(*context)] {
        absl::Status status = [&]() -> absl::Status {
          SYM_ASSIGN_OR_RETURN(execution::ValidateQuery query, convert::FromProto(*request));
          SYM_ASSIGN_OR_RETURN(execution::Validation validation,
                               execution::Validate(simulator_, query, call));
          convert::ToProto(validation, response);
          return absl::OkStatus();
        }();
        reactor->Finish(ToGrpcStatus(AsArgumentError(status)));
      });
  if (!queued) reactor->Finish(ToGrpcStatus(Overloaded()));
  return reactor.get();
}

}  // namespace symbolizer::server

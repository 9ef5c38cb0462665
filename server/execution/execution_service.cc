#include "server/execution/execution_service.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/execution/session.h"
#include "core/util/deadline.h"
#include "core/util/status_macros.h"
#include "prometheus/counter.h"
#include "prometheus/gauge.h"
#include "proto/convert/convert.h"
#include "proto/convert/execution_convert.h"
#include "server/common/deadline.h"
#include "server/common/memory.h"
#include "server/common/metrics.h"
#include "server/common/rpc_observer.h"
#include "server/common/status.h"

namespace symbolizer::server {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

// One stream. A read, the handling of the message on a worker, and the write of
// its answer follow each other strictly, so at most one of them is in flight;
// `mu_` guards the hand-offs with the reaper.
class ExecuteReactor final : public grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer> {
 public:
  ExecuteReactor(ExecutionServiceImpl& service, CallContext call)
      : service_(service), call_(std::move(call)) {}

  // Accepted: counts as a session and waits for the first request.
  void Begin() {
    counted_ = true;
    service_.metrics_.active.Increment();
    ReadNext();
  }
  void Reject(const grpc::Status& status) { End(status); }

  void OnReadDone(bool ok) override {
    {
      absl::MutexLock lock(&mu_);
      waiting_ = false;
      if (finished_) return;
    }
    if (!ok) {  // the client half-closed (or the call broke): the session ends
      Closed();
      return;
    }
    ++messages_;
    v1::ExecuteRequest request;
    if (!grpc::SerializationTraits<v1::ExecuteRequest>::Deserialize(&read_, &request).ok()) {
      End(ToGrpcStatus(absl::InvalidArgumentError(absl::StrCat(
          "message ", messages_, " of the stream is not a valid symbolizer.v1.ExecuteRequest ",
          "(malformed protobuf, or a string field that is not UTF-8)"))));
      return;
    }
    if (absl::Status full = service_.admission_.Admit("a session message"); !full.ok()) {
      End(ToGrpcStatus(full));
      return;
    }
    const bool queued =
        service_.pool_.TrySubmit([this, request = std::move(request)] { Handle(request); });
    if (!queued) {
      End(
          ToGrpcStatus(absl::ResourceExhaustedError("execution service is at its limit of "
                                                    "concurrent steps; retry later")));
    }
  }

  void OnWriteDone(bool ok) override {
    if (!ok) {
      End(grpc::Status(grpc::StatusCode::CANCELLED, "stream broken"));
      return;
    }
    ReadNext();
  }
  void OnCancel() override { cancel_.Cancel(); }
  void OnDone() override { service_.Release(this, counted_); }

  // From the reaper thread: ends a session idle for longer than `limit`.
  void ReapIfIdle(Clock::time_point now, absl::Duration limit) {
    {
      absl::MutexLock lock(&mu_);
      if (finished_ || !waiting_ || now - idle_since_ < absl::ToChronoNanoseconds(limit)) return;
      finished_ = true;
    }
    cancel_.Cancel();
    Finish(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        absl::StrCat("execution session idle for more than ",
                                     absl::FormatDuration(limit), "; reaped")));
  }

 private:
  void ReadNext() {
    {
      absl::MutexLock lock(&mu_);
      if (finished_) return;
      waiting_ = true;
      idle_since_ = Clock::now();
    }
    read_.Clear();
    StartRead(&read_);
  }

  // Finishes once.
  void End(const grpc::Status& status) {
    {
      absl::MutexLock lock(&mu_);
      if (finished_) return;
      finished_ = true;
    }
    Finish(status);
  }

  // Sends `response`; the last one also finishes the stream with OK.
  void Send(const execution::SessionUpdate& update, const v1::ExecuteResponse& response) {
    Count(update);
    bool own = false;
    written_.Clear();
    if (!grpc::SerializationTraits<v1::ExecuteResponse>::Serialize(response, &written_, &own)
             .ok()) {
      End(grpc::Status(grpc::StatusCode::INTERNAL, "cannot serialize an ExecuteResponse"));
      return;
    }
    if (update.status == execution::SessionStatus::kRunning) {
      StartWrite(&written_);
      return;
    }
    {
      absl::MutexLock lock(&mu_);
      if (finished_) return;
      finished_ = true;
    }
    service_.metrics_.ended.Add({{"status", execution::SessionStatusName(update.status)}})
        .Increment();
    StartWriteAndFinish(&written_, grpc::WriteOptions(), grpc::Status::OK);
  }

  void Count(const execution::SessionUpdate& update) {
    ExecutionMetrics& metrics = service_.metrics_;
    if (!update.divergence.empty()) metrics.divergences.Increment();
    if (update.replanned) metrics.replans.Increment();
  }

  void Closed() {
    if (session_ == nullptr) {
      End(ToGrpcStatus(absl::InvalidArgumentError("the stream closed before a start message")));
      return;
    }
    execution::SessionUpdate update = session_->Stop("the client closed the stream");
    v1::ExecuteResponse response;
    convert::ToProto(update, &response);
    Send(update, std::move(response));
  }

  // One request, on a worker.
  void Handle(const v1::ExecuteRequest& request) {
    absl::StatusOr<std::pair<execution::SessionUpdate, v1::ExecuteResponse>> answer =
        Answer(request);
    if (!answer.ok()) {
      absl::Status status = answer.status();
      // A world or engine nobody has is a bad argument, whatever the simulator
      // calls it.
      if (absl::IsNotFound(status)) status = absl::InvalidArgumentError(status.message());
      End(ToGrpcStatus(status));
      return;
    }
    Send(answer->first, std::move(answer->second));
  }

  absl::StatusOr<std::pair<execution::SessionUpdate, v1::ExecuteResponse>> Answer(
      const v1::ExecuteRequest& request) {
    v1::ExecuteResponse response;
    switch (request.kind_case()) {
      case v1::ExecuteRequest::kStart: {
        if (session_ != nullptr) {
          return absl::InvalidArgumentError("a session is opened once, by the first message");
        }
        SYM_ASSIGN_OR_RETURN(PlanRequest plan, convert::FromProto(request.start().plan()));
        SYM_ASSIGN_OR_RETURN(execution::MonitorOptions monitor,
                             convert::FromProto(request.start().monitor()));
        const int64_t memory = service_.max_plan_memory_bytes_;
        monitor.replan_budget = monitor.replan_budget.WithMemoryAtMost(memory);
        SearchControl control;
        control.budget =
            convert::FromProto(request.start().plan().budget()).WithMemoryAtMost(memory);
        control.deadline = call_.deadline;
        control.request_id = call_.request_id;  // child calls carry the session's id
        control.cancel = &cancel_;
        SYM_ASSIGN_OR_RETURN(execution::Session::Opened opened,
                             execution::Session::Open(service_.simulator_, service_.grounder_, plan,
                                                      monitor, control));
        session_ = std::move(opened.session);
        service_.plan_metrics_.RecordPlan(SearchOutcomeName(opened.plan.outcome),
                                          opened.plan.stats.expanded,
                                          opened.plan.stats.successor_calls);
        convert::ToProto(opened.update, &response);
        convert::ToProto(opened.plan, response.mutable_initial());
        return std::make_pair(std::move(opened.update), std::move(response));
      }
      case v1::ExecuteRequest::kReport: {
        if (session_ == nullptr) {
          return absl::InvalidArgumentError("the first message must be `start`");
        }
        SYM_ASSIGN_OR_RETURN(execution::StepReport report, convert::FromProto(request.report()));
        SYM_ASSIGN_OR_RETURN(execution::SessionUpdate update,
                             session_->Report(report, call_, &cancel_));
        convert::ToProto(update, &response);
        return std::make_pair(std::move(update), std::move(response));
      }
      case v1::ExecuteRequest::kStop: {
        if (session_ == nullptr) {
          return absl::InvalidArgumentError("the first message must be `start`");
        }
        execution::SessionUpdate update = session_->Stop(request.stop().reason());
        convert::ToProto(update, &response);
        return std::make_pair(std::move(update), std::move(response));
      }
      default:
        return absl::InvalidArgumentError("an ExecuteRequest needs start, report or stop");
    }
  }

  ExecutionServiceImpl& service_;
  const CallContext call_;  // the stream's deadline and request id
  CancellationFlag cancel_;
  bool counted_ = false;
  // Touched by one step at a time (read -> worker -> write).
  std::unique_ptr<execution::Session> session_;
  grpc::ByteBuffer read_;     // the request being read
  grpc::ByteBuffer written_;  // the response being written
  int messages_ = 0;          // requests read so far

  absl::Mutex mu_;
  bool finished_ ABSL_GUARDED_BY(mu_) = false;
  bool waiting_ ABSL_GUARDED_BY(mu_) = false;  // a read is pending
  Clock::time_point idle_since_ ABSL_GUARDED_BY(mu_);
};

ExecutionServiceImpl::ExecutionServiceImpl(SimulatorPort& simulator, Grounder& grounder,
                                           Metrics& metrics, ExecutionServiceOptions options)
    : simulator_(simulator),
      grounder_(grounder),
      metrics_(metrics),
      plan_metrics_(metrics),
      options_(options),
      max_plan_memory_bytes_(
          SearchMemoryBound(options.max_plan_memory_bytes, options.max_concurrent_steps)),
      admission_(options.max_memory_bytes),
      pool_(std::max(1, options.max_concurrent_steps), std::max(0, options.max_queued_steps)) {
  reaper_ = std::thread([this] { ReapIdle(); });
}

ExecutionServiceImpl::~ExecutionServiceImpl() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
  }
  reaper_.join();
}

grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* ExecutionServiceImpl::Execute(
    grpc::CallbackServerContext* context) {
  auto reactor = std::make_shared<ExecuteReactor>(*this, CallContextOf(*context));
  bool admitted = false;
  {
    absl::MutexLock lock(&mu_);
    calls_.emplace(reactor.get(), reactor);
    if (active_ < options_.max_sessions) {
      ++active_;
      admitted = true;
    }
  }
  if (admitted) {
    reactor->Begin();
  } else {
    reactor->Reject(ToGrpcStatus(absl::ResourceExhaustedError(
        absl::StrCat("execution service is at its limit of ", options_.max_sessions,
                     " open sessions; retry later"))));
  }
  return reactor.get();
}

int ExecutionServiceImpl::active_sessions() {
  absl::MutexLock lock(&mu_);
  return active_;
}

void ExecutionServiceImpl::Release(ExecuteReactor* reactor, bool counted) {
  std::shared_ptr<ExecuteReactor> owned;
  {
    absl::MutexLock lock(&mu_);
    auto it = calls_.find(reactor);
    if (it == calls_.end()) return;
    owned = std::move(it->second);
    calls_.erase(it);
    if (counted) --active_;
  }
  if (counted) metrics_.active.Decrement();
  // `owned` (and the session) is destroyed here, outside the lock, unless the
  // reaper still holds it for a moment.
}

void ExecutionServiceImpl::ReapIdle() {
  // Checks a few times per idle period, at least once a second.
  const absl::Duration period =
      std::clamp(options_.idle_timeout / 4, absl::Milliseconds(20), absl::Seconds(1));
  absl::MutexLock lock(&mu_);
  while (!stopping_) {
    mu_.AwaitWithTimeout(absl::Condition(&stopping_), period);
    if (stopping_) break;
    std::vector<std::shared_ptr<ExecuteReactor>> calls;
    calls.reserve(calls_.size());
    for (auto& [raw, call] : calls_) calls.push_back(call);
    mu_.Unlock();
    const auto now = Clock::now();
    for (const auto& call : calls) call->ReapIfIdle(now, options_.idle_timeout);
    calls.clear();  // a released call may be destroyed here, without the lock
    mu_.Lock();
  }
}

}  // namespace symbolizer::server

#include "client/remote_simulator.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/channel.h"
#include "core/util/moving_average.h"
#include "core/util/status_macros.h"
#include "grpc_health/v1/health.grpc.pb.h"
#include "proto/convert/convert.h"

namespace symbolizer::client {
namespace {

// How often a thread waiting for sub-batches looks at the search's cancellation flag.
constexpr absl::Duration kCancelPoll = absl::Milliseconds(5);

// Whether the server behind `channel` answers a health check within `timeout`. Any answer
// counts, UNIMPLEMENTED included (a server without the health service is still there); only
// silence, a refused connection or NOT_SERVING (a server shutting down) do not.
bool Answers(grpc::Channel& channel, absl::Duration timeout) {
  // A replica that was down has pushed its channel into exponential reconnect backoff (up to
  // minutes): start afresh, so a replica that returns is seen within one check.
  grpc::experimental::ChannelResetConnectionBackoff(&channel);
  auto stub = grpc::health::v1::Health::NewStub(
      std::shared_ptr<grpc::Channel>(&channel, [](grpc::Channel*) {}));
  grpc::ClientContext context;
  context.set_wait_for_ready(true);
  context.set_deadline(std::chrono::system_clock::now() + absl::ToChronoMilliseconds(timeout));
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status =
      stub->Check(&context, grpc::health::v1::HealthCheckRequest(), &response);
  switch (status.error_code()) {
    case grpc::StatusCode::OK:
      return response.status() == grpc::health::v1::HealthCheckResponse::SERVING;
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
    case grpc::StatusCode::CANCELLED:
      return false;
    default:
      return true;
  }
}

// Failures another replica may not share: the replica is gone or going (UNAVAILABLE, CANCELLED
// by a server shutting down, ABORTED), or this attempt ran out of its own time (`attempt`, earlier
// than the caller's `deadline`). Never once the caller's deadline has passed: that work is moot.
bool WorthRetrying(const absl::Status& status, const Deadline& deadline, const Deadline& attempt) {
  if (deadline.Expired()) return false;
  switch (status.code()) {
    case absl::StatusCode::kUnavailable:
    case absl::StatusCode::kAborted:
    case absl::StatusCode::kCancelled:
      return true;
    case absl::StatusCode::kDeadlineExceeded:
      return attempt.time_point() < deadline.time_point();
    default:
      return false;
  }
}

template <typename T>
const absl::Status& StatusOf(const absl::StatusOr<T>& s) {
  return s.status();
}

absl::Status AllFailed(size_t attempts, const absl::Status& last) {
  return absl::Status(last.code(),
                      absl::StrCat("simulator call failed on ", attempts,
                                   " attempt(s) over every replica; last: ", last.message()));
}

class RemoteSuccessorGenerator : public SuccessorGenerator {
 public:
  RemoteSuccessorGenerator(RemoteSimulator& simulator, RemoteSimulator::TaskShape task,
                           CallContext call, const CancellationFlag* cancel)
      : simulator_(simulator), task_(std::move(task)), call_(std::move(call)), cancel_(cancel) {}
  ~RemoteSuccessorGenerator() override {
    // Every RPC has ended (ExpandBatch waits for them); drain the queue's shutdown.
    cq_.Shutdown();
    void* tag;
    bool ok;
    while (cq_.Next(&tag, &ok)) {
    }
  }

  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) override {
    return simulator_.ExpandBatch(task_, states, call_, cancel_, cq_, costs_, out);
  }
  size_t preferred_batch() const override { return simulator_.options().batch_size; }

 private:
  RemoteSimulator& simulator_;
  const RemoteSimulator::TaskShape task_;
  const CallContext call_;
  const CancellationFlag* const cancel_;
  grpc::CompletionQueue cq_;
  ExpandCosts costs_;
};

}  // namespace

void ExpandCosts::Record(size_t states, double wall, double expand) {
  if (expand <= 0 || states == 0) return;
  seconds_per_state = MovingAverage(seconds_per_state, expand / static_cast<double>(states));
  call_overhead = MovingAverage(call_overhead, std::max(0.0, wall - expand));
}

size_t RemoteSimulator::SubBatches(size_t n, const ExpandCosts& costs) const {
  const size_t most = std::clamp<size_t>(n / options_.min_sub_batch, 1, options_.max_in_flight);
  if (!options_.split_by_cost || costs.seconds_per_state < 0) return most;
  // Going from k - 1 to k parts shortens each call by W / (k - 1) - W / k = W / (k (k - 1)).
  const double work = static_cast<double>(n) * costs.seconds_per_state;
  size_t parts = 1;
  while (parts < most && work / static_cast<double>(parts * (parts + 1)) > costs.call_overhead) {
    ++parts;
  }
  return parts;
}

absl::StatusOr<std::unique_ptr<RemoteSimulator>> RemoteSimulator::Create(
    std::vector<std::shared_ptr<grpc::Channel>> channels, RemoteSimulatorOptions options,
    std::vector<std::string> names) {
  return Make(std::move(channels), std::move(options), std::move(names), false);
}

absl::StatusOr<std::unique_ptr<RemoteSimulator>> RemoteSimulator::Make(
    std::vector<std::shared_ptr<grpc::Channel>> channels, RemoteSimulatorOptions options,
    std::vector<std::string> names, bool by_name) {
  if (channels.empty()) return absl::InvalidArgumentError("no simulator address given");
  if (names.empty()) {
    for (size_t i = 0; i < channels.size(); ++i) names.push_back(absl::StrCat("replica-", i));
  }
  if (names.size() != channels.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(names.size(), " replica names for ", channels.size(), " channels"));
  }
  for (auto& channel : channels) {
    if (channel == nullptr) return absl::InvalidArgumentError("null simulator channel");
  }
  options.batch_size = std::max<size_t>(1, options.batch_size);
  options.max_in_flight = std::max<size_t>(1, options.max_in_flight);
  options.min_sub_batch = std::max<size_t>(1, options.min_sub_batch);
  auto simulator =
      std::make_unique<RemoteSimulator>(std::move(channels), options, std::move(names));
  simulator->by_name_ = by_name;
  simulator->prober_ = std::thread([s = simulator.get()] { s->Probe(); });
  return simulator;
}

absl::StatusOr<std::unique_ptr<RemoteSimulator>> RemoteSimulator::Connect(
    const std::vector<std::string>& addresses, RemoteSimulatorOptions options) {
  std::vector<std::shared_ptr<grpc::Channel>> channels;
  for (const std::string& a : addresses) {
    if (a.empty()) return absl::InvalidArgumentError("empty simulator address");
    channels.push_back(MakeChannel(a, options.security));
  }
  return Make(std::move(channels), options, addresses, true);
}

RemoteSimulator::RemoteSimulator(std::vector<std::shared_ptr<grpc::Channel>> channels,
                                 RemoteSimulatorOptions options, std::vector<std::string> names)
    : options_(options),
      names_(std::move(names)),
      resolved_(names_.size()),
      down_(std::make_unique<std::atomic<bool>[]>(names_.size())),
      suspect_(std::make_unique<std::atomic<bool>[]>(names_.size())),
      spec_calls_left_(std::make_unique<std::atomic<int>[]>(names_.size())) {
  for (size_t i = 0; i < names_.size(); ++i) {
    auto client = std::make_unique<SimulatorClient>(channels[i]);
    replicas_.push_back(std::make_shared<Replica>(Replica{channels[i], std::move(client)}));
    down_[i].store(false);
    suspect_[i].store(false);
    spec_calls_left_[i].store(0);
  }
}

std::shared_ptr<RemoteSimulator::Replica> RemoteSimulator::ReplicaAt(size_t r) const {
  absl::MutexLock lock(&replicas_mu_);
  return replicas_[r];
}

RemoteSimulator::~RemoteSimulator() {
  {
    absl::MutexLock lock(&probe_mu_);
    stop_ = true;
  }
  if (prober_.joinable()) prober_.join();  // started by Create and Connect
}

size_t RemoteSimulator::Pick(size_t preferred) const {
  const size_t n = names_.size();
  for (size_t i = 0; i < n; ++i) {
    const size_t r = (preferred + i) % n;
    if (!down(r)) return r;
  }
  return preferred % n;
}

void RemoteSimulator::MarkFailed(size_t replica) {
  down_[replica].store(true, std::memory_order_relaxed);
  absl::MutexLock lock(&probe_mu_);
  probe_wanted_ = true;
}

void RemoteSimulator::MarkHealthy(size_t replica) {
  down_[replica].store(false, std::memory_order_relaxed);
}

void RemoteSimulator::Suspect(size_t replica) {
  suspect_[replica].store(true, std::memory_order_relaxed);
  absl::MutexLock lock(&probe_mu_);
  probe_wanted_ = true;
}

void RemoteSimulator::Judge(size_t replica, const absl::Status& status, const Deadline& deadline,
                            const Deadline& attempt) {
  if (status.ok()) {
    MarkHealthy(replica);
  } else if (WorthRetrying(status, deadline, attempt)) {
    MarkFailed(replica);
  } else if (absl::IsDeadlineExceeded(status)) {
    // The caller's own deadline ended the attempt: a slow call, or a stalled replica.
    Suspect(replica);
  }
}

void RemoteSimulator::Reresolve() {
  for (size_t r = 0; r < names_.size(); ++r) {
    std::vector<std::string> addresses = ResolveNow(names_[r]);
    if (addresses.empty() || addresses == resolved_[r]) continue;
    const bool first = resolved_[r].empty();
    resolved_[r] = std::move(addresses);
    if (first) continue;  // what the channel made at the start resolved too
    std::shared_ptr<grpc::Channel> channel = MakeChannel(names_[r], options_.security);
    auto replica =
        std::make_shared<Replica>(Replica{channel, std::make_unique<SimulatorClient>(channel)});
    absl::MutexLock lock(&replicas_mu_);
    replicas_[r] = std::move(replica);
  }
}

void RemoteSimulator::Probe() {
  if (by_name_) Reresolve();
  for (;;) {
    {
      absl::MutexLock lock(&probe_mu_);
      auto wake = [this]()
                      ABSL_EXCLUSIVE_LOCKS_REQUIRED(probe_mu_) { return stop_ || probe_wanted_; };
      if (by_name_) {
        probe_mu_.AwaitWithTimeout(absl::Condition(&wake), options_.resolve_interval);
      } else {
        probe_mu_.Await(absl::Condition(&wake));
      }
      if (stop_) return;
      probe_wanted_ = false;
    }
    if (by_name_) Reresolve();
    bool again = false;
    for (size_t r = 0; r < names_.size(); ++r) {
      const bool suspected = suspect_[r].exchange(false, std::memory_order_relaxed);
      if (!suspected && !down(r)) continue;
      if (Answers(*ReplicaAt(r)->channel, options_.probe_timeout)) {
        MarkHealthy(r);
      } else {
        down_[r].store(true, std::memory_order_relaxed);
        again = true;
      }
    }
    absl::MutexLock lock(&probe_mu_);
    if (again) {
      probe_wanted_ = true;
      auto stopped = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(probe_mu_) { return stop_; };
      if (probe_mu_.AwaitWithTimeout(absl::Condition(&stopped), options_.probe_interval)) return;
    }
  }
}

void RemoteSimulator::ObserveAttempt(size_t replica, absl::StatusCode code) const {
  if (options_.observer != nullptr) options_.observer->OnAttempt(names_[replica], code);
}

void RemoteSimulator::ObserveFailover(size_t from, size_t to) const {
  if (options_.observer != nullptr) options_.observer->OnFailover(names_[from], names_[to]);
}

Deadline RemoteSimulator::AttemptDeadline(const Deadline& deadline, absl::Duration timeout) {
  if (timeout == absl::InfiniteDuration()) return deadline;
  return deadline.Min(Deadline::In(timeout));
}

template <typename Call>
auto RemoteSimulator::WithFailover(const CallContext& caller, absl::Duration timeout, Call call) {
  const Deadline& deadline = caller.deadline;
  const size_t attempts = names_.size() + 1;
  size_t replica = Pick(next_.fetch_add(1, std::memory_order_relaxed));
  for (size_t attempt = 1;; ++attempt) {
    const Deadline attempt_deadline = AttemptDeadline(deadline, timeout);
    auto result = call(*ReplicaAt(replica)->client, caller.Within(attempt_deadline));
    const absl::Status& status = StatusOf(result);
    ObserveAttempt(replica, status.code());
    Judge(replica, status, deadline, attempt_deadline);
    if (status.ok() || !WorthRetrying(status, deadline, attempt_deadline)) return result;
    if (attempt >= attempts) {
      decltype(result) failed = AllFailed(attempt, status);
      return failed;
    }
    const size_t failed = replica;
    replica = Pick(replica + 1);
    ObserveFailover(failed, replica);
  }
}

absl::Status RemoteSimulator::Remember(const TaskSpec& spec, const TaskInfo& info) {
  const convert::TaskBounds bounds = convert::BoundsOf(info);
  absl::MutexLock lock(&mu_);
  auto it = shapes_.find(spec.Fingerprint());
  if (it != shapes_.end() && it->second.spec == spec) {
    // Every reply is checked against the first shape seen, so a replica that compiles the task
    // otherwise (another version, or a faulty one) must not replace it.
    const convert::TaskBounds& known = it->second.bounds;
    if (known.num_atoms != bounds.num_atoms || known.num_actions != bounds.num_actions) {
      return absl::FailedPreconditionError(absl::StrCat(
          "simulator replicas disagree about the task: one compiles it to ", known.num_atoms,
          " atoms and ", known.num_actions, " actions, another to ", bounds.num_atoms, " and ",
          bounds.num_actions, " (are they different versions?)"));
    }
    return absl::OkStatus();
  }
  if (shapes_.size() >= options_.info_cache_capacity) shapes_.clear();
  shapes_[spec.Fingerprint()] = TaskShape{spec, convert::TaskKey(spec), bounds};
  return absl::OkStatus();
}

absl::StatusOr<RemoteSimulator::TaskShape> RemoteSimulator::ShapeOf(const TaskSpec& spec,
                                                                    const CallContext& call) {
  {
    absl::MutexLock lock(&mu_);
    auto it = shapes_.find(spec.Fingerprint());
    if (it != shapes_.end() && it->second.spec == spec) return it->second;
  }
  SYM_ASSIGN_OR_RETURN(ResetResult reset, Reset(spec, false, call));
  return TaskShape{spec, convert::TaskKey(spec), convert::BoundsOf(reset.info)};
}

absl::StatusOr<ResetResult> RemoteSimulator::Reset(const TaskSpec& spec, bool render,
                                                   const CallContext& call) {
  SYM_ASSIGN_OR_RETURN(ResetResult result,
                       WithFailover(call, options_.reset_attempt_timeout,
                                    [&](SimulatorClient& client, const CallContext& d) {
                                      return client.Reset(spec, render, d);
                                    }));
  SYM_RETURN_IF_ERROR(Remember(spec, result.info));
  return result;
}

absl::StatusOr<std::unique_ptr<SuccessorGenerator>> RemoteSimulator::Successors(
    const TaskSpec& spec, const CallContext& call, const CancellationFlag* cancel) {
  SYM_ASSIGN_OR_RETURN(TaskShape shape, ShapeOf(spec, call));
  return std::unique_ptr<SuccessorGenerator>(
      std::make_unique<RemoteSuccessorGenerator>(*this, std::move(shape), call, cancel));
}

absl::StatusOr<std::optional<State>> RemoteSimulator::Step(const TaskSpec& spec, const State& state,
                                                           ActionId action,
                                                           const CallContext& call) {
  SYM_ASSIGN_OR_RETURN(TaskShape shape, ShapeOf(spec, call));
  if (action >= shape.bounds.num_actions) {
    return absl::InvalidArgumentError(absl::StrCat("action id ", action, " is outside the ",
                                                   shape.bounds.num_actions, "-action space"));
  }
  SYM_ASSIGN_OR_RETURN(std::optional<State> next,
                       WithFailover(call, options_.attempt_timeout,
                                    [&](SimulatorClient& client, const CallContext& d) {
                                      return client.Step(spec, state, action, d, shape.key);
                                    }));
  if (next) SYM_RETURN_IF_ERROR(convert::CheckState(next->view(), shape.bounds, "step reply"));
  return next;
}

absl::StatusOr<Observation> RemoteSimulator::Render(const TaskSpec& spec, const State& state,
                                                    const CallContext& call) {
  return WithFailover(call, options_.attempt_timeout,
                      [&](SimulatorClient& client, const CallContext& d) {
                        return client.Render(spec, state, RenderSettings{}, d);
                      });
}

absl::StatusOr<std::string> RemoteSimulator::BuiltinDomain(const std::string& world,
                                                           const CallContext& call) {
  SYM_ASSIGN_OR_RETURN(std::vector<WorldDescription> worlds,
                       WithFailover(call, options_.attempt_timeout,
                                    [](SimulatorClient& client, const CallContext& d) {
                                      return client.ListWorlds(d);
                                    }));
  const std::string name = world.empty() ? "pddl" : world;
  std::vector<std::string> names;
  for (WorldDescription& w : worlds) {
    if (w.name == name) return std::move(w.domain_pddl);
    names.push_back(w.name);
  }
  return absl::NotFoundError(
      absl::StrCat("unknown world '", name, "'; known worlds: ", absl::StrJoin(names, ", ")));
}

namespace {

// One sub-batch of an Expand call and its current attempt.
struct SubBatch {
  size_t first = 0;
  size_t count = 0;
  size_t replica = 0;
  std::shared_ptr<void> replica_held;  // its channel and client, kept while the call runs
  size_t failures = 0;                 // attempts that failed in a way worth retrying elsewhere
  v1::ExpandRequest request;
  v1::ExpandResponse response;
  std::unique_ptr<grpc::ClientContext> context;
  std::unique_ptr<grpc::ClientAsyncResponseReaderInterface<v1::ExpandResponse>> reader;
  grpc::Status status;
  Deadline attempt_deadline = Deadline::Infinite();
  std::chrono::steady_clock::time_point started;
  bool in_flight = false;
};

}  // namespace

absl::Status RemoteSimulator::ExpandBatch(const TaskShape& task, absl::Span<const StateView> states,
                                          const CallContext& call, const CancellationFlag* cancel,
                                          grpc::CompletionQueue& cq, ExpandCosts& costs,
                                          ExpandResult& out) {
  const Deadline& deadline = call.deadline;
  auto cancelled = [cancel] { return cancel != nullptr && cancel->cancelled(); };
  if (cancelled()) return absl::CancelledError("expand: the search was cancelled");
  if (deadline.Expired()) return absl::DeadlineExceededError("expand: deadline passed");
  out.Clear(task.bounds.words_per_state());
  if (states.empty()) return absl::OkStatus();

  // Contiguous sub-batches, as many as pay.
  const size_t n = states.size();
  const size_t parts = SubBatches(n, costs);
  std::vector<SubBatch> subs(parts);
  const size_t first_replica = next_.fetch_add(parts, std::memory_order_relaxed);
  for (size_t i = 0; i < parts; ++i) {
    SubBatch& sub = subs[i];
    sub.first = n * i / parts;
    sub.count = n * (i + 1) / parts - sub.first;
    SYM_RETURN_IF_ERROR(SimulatorClient::FillExpandStates(
        states.subspan(sub.first, sub.count), task.bounds.words_per_state(), sub.request));
    sub.request.set_task_key(task.key);
    sub.request.set_successors_as_flips(options_.successors_as_flips);
    sub.replica = Pick(first_replica + i);
  }

  size_t in_flight = 0;
  auto launch = [&](SubBatch& sub) {
    if (!sub.request.has_spec() &&
        spec_calls_left_[sub.replica].load(std::memory_order_relaxed) > 0 &&
        spec_calls_left_[sub.replica].fetch_sub(1, std::memory_order_relaxed) > 0) {
      convert::ToProto(task.spec, sub.request.mutable_spec());
    }
    sub.context = std::make_unique<grpc::ClientContext>();
    sub.attempt_deadline = AttemptDeadline(deadline, options_.attempt_timeout);
    SetCallContext(*sub.context, call.Within(sub.attempt_deadline));
    sub.response.Clear();
    sub.started = std::chrono::steady_clock::now();
    sub.in_flight = true;
    ++in_flight;
    std::shared_ptr<Replica> replica = ReplicaAt(sub.replica);
    sub.reader = replica->client->StartExpand(sub.context.get(), sub.request, &cq);
    sub.replica_held = std::move(replica);
    sub.reader->Finish(&sub.response, &sub.status, &sub);
  };
  // The next finished sub-batch, or nullptr when `poll` passed first.
  auto next_finished = [&](absl::Duration poll) -> SubBatch* {
    void* tag = nullptr;
    bool ok = false;
    const auto until = std::chrono::system_clock::now() + absl::ToChronoNanoseconds(poll);
    if (cq.AsyncNext(&tag, &ok, until) != grpc::CompletionQueue::GOT_EVENT) return nullptr;
    SubBatch* sub = static_cast<SubBatch*>(tag);
    sub->in_flight = false;
    --in_flight;
    ObserveAttempt(sub->replica, static_cast<absl::StatusCode>(sub->status.error_code()));
    return sub;
  };
  // Stops every RPC still running and waits for them to end (their tags point into `subs`).
  auto abandon = [&](absl::Status why) {
    for (SubBatch& sub : subs) {
      if (sub.in_flight) sub.context->TryCancel();
    }
    while (in_flight > 0) next_finished(absl::Seconds(1));
    return why;
  };

  for (SubBatch& sub : subs) launch(sub);
  size_t succeeded = 0;
  while (succeeded < parts) {
    SubBatch* sub = next_finished(kCancelPoll);
    if (cancelled()) return abandon(absl::CancelledError("expand: the search was cancelled"));
    if (sub == nullptr) {
      if (deadline.Expired()) {
        for (const SubBatch& open : subs) {
          if (open.in_flight) Suspect(open.replica);
        }
        return abandon(absl::DeadlineExceededError("expand: deadline passed"));
      }
      continue;
    }
    const absl::Status status = FromGrpcStatus(sub->status, "Expand");
    Judge(sub->replica, status, deadline, sub->attempt_deadline);
    if (status.ok()) {
      costs.Record(
          sub->count,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - sub->started).count(),
          sub->response.expand_seconds());
      ++succeeded;
    } else if (deadline.Expired()) {
      return abandon(absl::DeadlineExceededError("expand: deadline passed"));
    } else if (status.code() == absl::StatusCode::kFailedPrecondition && !sub->request.has_spec()) {
      // A server behind this replica's channel has not compiled the task yet: send the spec,
      // with this call and the channel's next few (which the channel may give to that server).
      spec_calls_left_[sub->replica].store(kSpecCallsAfterMiss, std::memory_order_relaxed);
      convert::ToProto(task.spec, sub->request.mutable_spec());
      launch(*sub);
    } else if (WorthRetrying(status, deadline, sub->attempt_deadline)) {
      // Like WithFailover: every replica once, plus one more try (a dns:/// channel balances
      // over several servers by itself).
      if (++sub->failures > names_.size()) return abandon(AllFailed(sub->failures, status));
      const size_t failed = sub->replica;
      sub->replica = Pick(sub->replica + 1);
      ObserveFailover(failed, sub->replica);
      launch(*sub);
    } else {
      return abandon(status);
    }
  }

  // Merge in batch order: the result does not depend on which replica answered when.
  for (const SubBatch& sub : subs) {
    SYM_RETURN_IF_ERROR(convert::AppendFromProto(sub.response, sub.count, task.bounds, out,
                                                 states.subspan(sub.first, sub.count)));
  }
  return absl::OkStatus();
}

}  // namespace symbolizer::client

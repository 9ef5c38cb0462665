#include "server/simulator/simulator_service.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/util/moving_average.h"
#include "core/util/status_macros.h"
#include "proto/convert/convert.h"
#include "server/common/deadline.h"
#include "server/common/metrics.h"
#include "server/common/status.h"

namespace symbolizer::server {
namespace {

// States are expanded this many at a time: between chunks the call's deadline is checked, so an
// abandoned batch stops early; within a chunk the world checks the reply's budget before each
// parent's successors are allocated.
constexpr size_t kExpandChunk = 64;

absl::Status OverLimit(absl::string_view what, size_t limit, absl::string_view flag) {
  return absl::ResourceExhaustedError(
      absl::StrCat(what, " exceeds the limit of ", limit, " (--", flag, ")"));
}

// A state of `info`'s task from the wire: size and padding checked.
absl::StatusOr<State> StateOf(const v1::State& wire, const TaskInfo& info) {
  SYM_ASSIGN_OR_RETURN(State state, convert::FromProto(wire, info.words_per_state(), &info));
  SYM_RETURN_IF_ERROR(convert::CheckState(state.view(), convert::BoundsOf(info), "state"));
  return state;
}

absl::Status DoStep(const sim::WorldTask& task, const v1::StepRequest& request,
                    v1::StepResponse& response) {
  const TaskInfo& info = task.info();
  SYM_ASSIGN_OR_RETURN(State state, StateOf(request.state(), info));
  ActionId action = 0;
  switch (request.action_ref_case()) {
    case v1::StepRequest::kActionId:
      action = request.action_id();
      if (action >= info.actions.size()) {
        return absl::InvalidArgumentError(absl::StrCat("action id ", action, " is outside the ",
                                                       info.actions.size(), "-action space"));
      }
      break;
    case v1::StepRequest::kAction: {
      GroundAction named = convert::FromProto(request.action());
      std::optional<ActionId> id = info.FindAction(named);
      if (!id) {
        return absl::InvalidArgumentError(
            absl::StrCat("action ", named.ToString(), " is not in the task's action space"));
      }
      action = *id;
      break;
    }
    default:
      return absl::InvalidArgumentError("step request names no action");
  }
  SYM_ASSIGN_OR_RETURN(std::optional<State> next, task.Step(state.view(), action));
  response.set_applicable(next.has_value());
  if (next) convert::ToProtoWithAtoms(info, next->view(), response.mutable_next());
  return absl::OkStatus();
}

// Bytes the reply has so far: bits and snapshots, plus at most 5 bytes per varint.
size_t ReplyBytes(const v1::ExpandResponse& response, size_t snapshot_bytes) {
  return response.bits().size() + response.flips().size() + snapshot_bytes +
         5 * static_cast<size_t>(response.action_size() + response.begin_size());
}

absl::Status DoExpand(SimulatorMetrics& metrics, const sim::WorldTask& task,
                      const v1::ExpandRequest& request, const SimulatorLimits& limits,
                      const StopToken& stop, v1::ExpandResponse& response) {
  const TaskInfo& info = task.info();
  const size_t words = info.words_per_state();
  const uint32_t n = request.num_states();
  if (n > limits.max_expand_states) {
    return OverLimit(absl::StrCat("an expand batch of ", n, " states"), limits.max_expand_states,
                     "max_expand_states");
  }
  if (request.snapshots_size() != 0 && static_cast<uint32_t>(request.snapshots_size()) != n) {
    return absl::InvalidArgumentError(absl::StrCat("expand request has ", request.snapshots_size(),
                                                   " snapshots for ", n, " states"));
  }
  std::vector<uint64_t> bits;
  SYM_RETURN_IF_ERROR(
      convert::ReadBits(request.bits(), size_t{n} * words, "expand request", &bits));
  std::vector<StateView> views;
  views.reserve(n);
  for (uint32_t i = 0; i < n; ++i) {
    const absl::Span<const uint64_t> state(bits.data() + size_t{i} * words, words);
    if (!PaddingClear(state, info.atoms.size())) {  // the message only when it fails
      return convert::CheckState(StateView{state, ""}, convert::BoundsOf(info),
                                 absl::StrCat("expand state ", i));
    }
    views.push_back(StateView{state, request.snapshots_size() == 0
                                         ? absl::string_view()
                                         : absl::string_view(request.snapshots(i))});
  }
  response.Clear();
  response.set_words_per_state(static_cast<uint32_t>(words));
  response.add_begin(0);
  ExpandResult chunk;
  size_t snapshot_bytes = 0;
  for (size_t first = 0; first < n; first += kExpandChunk) {
    SYM_RETURN_IF_ERROR(stop.Check("expanding"));
    const size_t count = std::min<size_t>(kExpandChunk, n - first);
    chunk.Clear(words);
    // The chunk may hold what the reply has left, in memory as well as on the wire (a successor
    // in flips is smaller in the reply than in the chunk, so this is the stricter bound).
    const size_t successors = static_cast<size_t>(response.action_size());
    const size_t bytes = ReplyBytes(response, snapshot_bytes);
    auto left = [](size_t limit, size_t used) { return used >= limit ? 0 : limit - used; };
    chunk.budget.max_successors = left(limits.max_expand_successors, successors);
    chunk.budget.max_bytes = left(limits.max_expand_reply_bytes, bytes);
    const absl::Span<const StateView> parents = absl::MakeConstSpan(views).subspan(first, count);
    if (absl::Status status = task.Expand(parents, chunk); !status.ok()) {
      const std::string so_far =
          absl::StrCat(" (after ", first + chunk.num_parents(), " of ", n, " states)");
      switch (chunk.exhausted) {
        case ExpandResult::Exhausted::kSuccessors:
          return OverLimit(absl::StrCat("the reply's successors", so_far),
                           limits.max_expand_successors, "max_expand_successors");
        case ExpandResult::Exhausted::kBytes:
          return OverLimit(absl::StrCat("the reply's bytes", so_far), limits.max_expand_reply_bytes,
                           "max_expand_reply_bytes");
        case ExpandResult::Exhausted::kNone:
          return status;
      }
    }
    convert::AppendToProto(chunk, &response,
                           request.successors_as_flips() ? parents : absl::Span<const StateView>());
    for (const std::string& snapshot : chunk.snapshots) snapshot_bytes += snapshot.size();
    // Flips of a successor that differs in many atoms can outgrow its bits.
    if (const size_t reply = ReplyBytes(response, snapshot_bytes);
        reply > limits.max_expand_reply_bytes) {
      return OverLimit(absl::StrCat("the reply's ", reply, " bytes (after ", first + count, " of ",
                                    n, " states)"),
                       limits.max_expand_reply_bytes, "max_expand_reply_bytes");
    }
  }
  metrics.RecordExpand(n, response.action_size());
  return absl::OkStatus();
}

absl::Status DoRender(const sim::WorldTask& task, const v1::RenderRequest& request,
                      v1::RenderResponse& response) {
  SYM_ASSIGN_OR_RETURN(State state, StateOf(request.state(), task.info()));
  sim::RenderOptions options;
  options.width = request.options().width();
  options.height = request.options().height();
  if (!request.options().format().empty()) options.format = request.options().format();
  if (options.width < 0 || options.height < 0 || options.width > 8192 || options.height > 8192) {
    return absl::InvalidArgumentError("render size must be between 0 and 8192 pixels");
  }
  if (options.format != "png" && options.format != "jpeg") {
    return absl::InvalidArgumentError(
        absl::StrCat("render format '", options.format, "' is not png or jpeg"));
  }
  SYM_ASSIGN_OR_RETURN(Observation observation, task.Render(state.view(), options));
  convert::ToProto(observation, response.mutable_observation());
  return absl::OkStatus();
}

absl::Status DoGroundTruth(const sim::WorldTask& task, const v1::GroundTruthRequest& request,
                           v1::GroundTruthResponse& response) {
  SYM_ASSIGN_OR_RETURN(State state, StateOf(request.state(), task.info()));
  convert::ToProtoList(task.info().objects, response.mutable_objects());
  convert::ToProtoList(task.GroundTruth(state.view()), response.mutable_atoms());
  return absl::OkStatus();
}

}  // namespace

SimulatorServiceImpl::SimulatorServiceImpl(sim::Simulator& simulator, Metrics& metrics,
                                           size_t key_capacity, SimulatorLimits limits)
    : simulator_(simulator),
      metrics_(metrics),
      limits_(limits),
      keys_(key_capacity < 1 ? 1 : key_capacity),
      workers_(limits.workers > 0
                   ? limits.workers
                   : static_cast<int>(std::max(2u, std::thread::hardware_concurrency())),
               limits.max_queued_calls) {}

template <typename Work>
grpc::ServerUnaryReactor* SimulatorServiceImpl::OnWorker(Context* context, Work work) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  if (!workers_.TrySubmit(
          [reactor, work = std::move(work)]() mutable { reactor->Finish(work()); })) {
    reactor->Finish(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                                 absl::StrCat("the simulator is busy: ", limits_.max_queued_calls,
                                              " calls wait for a worker (--max_queued_calls)")));
  }
  return reactor;
}

grpc::ServerUnaryReactor* SimulatorServiceImpl::ListWorlds(Context* context,
                                                           const v1::ListWorldsRequest*,
                                                           v1::ListWorldsResponse* response) {
  for (const sim::WorldEntry* entry : simulator_.registry().List()) {
    v1::WorldInfo* world = response->add_worlds();
    world->set_name(entry->name);
    world->set_description(entry->description);
    convert::ToProtoList(entry->options, world->mutable_options());
    world->set_domain_pddl(entry->domain_pddl);
  }
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerUnaryReactor* SimulatorServiceImpl::Reset(Context* context,
                                                      const v1::ResetRequest* request,
                                                      v1::ResetResponse* response) {
  return OnWorker(context, [=, this] { return RunReset(*context, *request, *response); });
}

grpc::ServerUnaryReactor* SimulatorServiceImpl::Step(Context* context,
                                                     const v1::StepRequest* request,
                                                     v1::StepResponse* response) {
  return OnWorker(context, [=, this] { return RunStep(*context, *request, *response); });
}

grpc::ServerUnaryReactor* SimulatorServiceImpl::Expand(Context* context,
                                                       const v1::ExpandRequest* request,
                                                       v1::ExpandResponse* response) {
  std::shared_ptr<KnownTask> known;
  if (!request->has_spec() && !request->task_key().empty()) known = FindKey(request->task_key());
  const double per_state = known != nullptr ? known->seconds_per_state.load() : -1;
  const bool inline_batch =
      per_state >= 0 && per_state * request->num_states() <= kInlineExpandBudgetSeconds;
  metrics_.RecordExpandThread(inline_batch);
  if (inline_batch) {
    grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
    reactor->Finish(RunExpand(*context, *request, std::move(known), *response));
    return reactor;
  }
  // The entry found above goes along, so the worker does not look the key up again.
  return OnWorker(context, [this, context, request, response, known = std::move(known)] {
    return RunExpand(*context, *request, known, *response);
  });
}

grpc::ServerUnaryReactor* SimulatorServiceImpl::Render(Context* context,
                                                       const v1::RenderRequest* request,
                                                       v1::RenderResponse* response) {
  return OnWorker(context, [=, this] { return RunRender(*context, *request, *response); });
}

grpc::ServerUnaryReactor* SimulatorServiceImpl::GroundTruth(Context* context,
                                                            const v1::GroundTruthRequest* request,
                                                            v1::GroundTruthResponse* response) {
  return OnWorker(context, [=, this] { return RunGroundTruth(*context, *request, *response); });
}

grpc::Status SimulatorServiceImpl::RunReset(Context& context, const v1::ResetRequest& request,
                                            v1::ResetResponse& response) {
  if (absl::Status ok = CheckSpec(request.spec()); !ok.ok()) return ToGrpcStatus(ok);
  absl::StatusOr<ResetResult> result = simulator_.Reset(
      convert::FromProto(request.spec()), request.render(), StopTokenFromContext(context));
  if (!result.ok()) return ToGrpcStatus(result.status());
  convert::ToProto(result->info, response.mutable_info());
  if (result->observation) convert::ToProto(*result->observation, response.mutable_observation());
  response.set_completed_problem_pddl(std::move(result->completed_problem_pddl));
  return grpc::Status::OK;
}

grpc::Status SimulatorServiceImpl::RunStep(Context& context, const v1::StepRequest& request,
                                           v1::StepResponse& response) {
  absl::StatusOr<std::shared_ptr<const sim::WorldTask>> task =
      TaskFor(request.spec(), request.task_key(), StopTokenFromContext(context));
  if (!task.ok()) return ToGrpcStatus(task.status());
  return ToGrpcStatus(DoStep(**task, request, response));
}

grpc::Status SimulatorServiceImpl::RunExpand(Context& context, const v1::ExpandRequest& request,
                                             std::shared_ptr<KnownTask> known,
                                             v1::ExpandResponse& response) {
  // A sub-batch whose caller has gone (cancelled, or failed over elsewhere) is not worth computing.
  if (context.IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "expand cancelled");
  const StopToken stop = StopTokenFromContext(context);
  std::shared_ptr<const sim::WorldTask> task;
  if (known != nullptr) {
    task = known->task;
  } else {
    absl::StatusOr<std::shared_ptr<const sim::WorldTask>> found =
        TaskFor(request.spec(), request.task_key(), stop, &known);
    if (!found.ok()) return ToGrpcStatus(found.status());
    task = *std::move(found);
  }
  const auto start = std::chrono::steady_clock::now();
  const absl::Status status = DoExpand(metrics_, *task, request, limits_, stop, response);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!status.ok()) return ToGrpcStatus(status);
  response.set_expand_seconds(seconds);
  if (known != nullptr && request.num_states() > 0) {
    known->seconds_per_state.store(
        MovingAverage(known->seconds_per_state.load(), seconds / request.num_states()));
  }
  return grpc::Status::OK;
}

grpc::Status SimulatorServiceImpl::RunRender(Context& context, const v1::RenderRequest& request,
                                             v1::RenderResponse& response) {
  absl::StatusOr<std::shared_ptr<const sim::WorldTask>> task =
      TaskOf(request.spec(), StopTokenFromContext(context));
  if (!task.ok()) return ToGrpcStatus(task.status());
  return ToGrpcStatus(DoRender(**task, request, response));
}

grpc::Status SimulatorServiceImpl::RunGroundTruth(Context& context,
                                                  const v1::GroundTruthRequest& request,
                                                  v1::GroundTruthResponse& response) {
  absl::StatusOr<std::shared_ptr<const sim::WorldTask>> task =
      TaskOf(request.spec(), StopTokenFromContext(context));
  if (!task.ok()) return ToGrpcStatus(task.status());
  return ToGrpcStatus(DoGroundTruth(**task, request, response));
}

absl::Status SimulatorServiceImpl::CheckSpec(const v1::TaskSpec& spec) const {
  if (spec.world().empty()) return absl::InvalidArgumentError("task spec has no world");
  const size_t bytes =
      spec.domain_pddl().size() + spec.problem_pddl().size() + spec.options_json().size();
  if (bytes > limits_.max_spec_bytes) {
    return OverLimit(absl::StrCat("a task spec of ", bytes, " bytes"), limits_.max_spec_bytes,
                     "max_spec_bytes");
  }
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<const sim::WorldTask>> SimulatorServiceImpl::TaskOf(
    const v1::TaskSpec& spec, const StopToken& stop) {
  SYM_RETURN_IF_ERROR(CheckSpec(spec));
  return simulator_.Task(convert::FromProto(spec), stop);
}

absl::StatusOr<std::shared_ptr<const sim::WorldTask>> SimulatorServiceImpl::TaskFor(
    const v1::TaskSpec& spec, const std::string& task_key, const StopToken& stop,
    std::shared_ptr<KnownTask>* known) {
  if (spec.world().empty()) {
    if (task_key.empty()) return absl::InvalidArgumentError("task spec has no world");
    if (std::shared_ptr<KnownTask> entry = FindKey(task_key)) {
      std::shared_ptr<const sim::WorldTask> task = entry->task;
      if (known != nullptr) *known = std::move(entry);
      return task;
    }
    return absl::FailedPreconditionError(
        "this simulator replica does not know the task key; resend the call with its spec");
  }
  if (task_key.empty()) return TaskOf(spec, stop);
  if (convert::TaskKey(spec) != task_key) {
    return absl::InvalidArgumentError("task_key does not match the task spec");
  }
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const sim::WorldTask> task, TaskOf(spec, stop));
  std::shared_ptr<KnownTask> entry = RememberKey(task_key, task);
  if (known != nullptr) *known = std::move(entry);
  return task;
}

std::shared_ptr<SimulatorServiceImpl::KnownTask> SimulatorServiceImpl::FindKey(
    const std::string& key) {
  absl::MutexLock lock(&mu_);
  const std::shared_ptr<KnownTask>* entry = keys_.Find(key);
  return entry != nullptr ? *entry : nullptr;
}

std::shared_ptr<SimulatorServiceImpl::KnownTask> SimulatorServiceImpl::RememberKey(
    const std::string& key, std::shared_ptr<const sim::WorldTask> task) {
  absl::MutexLock lock(&mu_);
  std::shared_ptr<KnownTask>* entry = keys_.FindOrInsert(key, nullptr);
  // A key seen again keeps its costs unless the task was compiled anew (the simulator's cache
  // may have dropped the old one).
  if (entry == nullptr) return std::make_shared<KnownTask>(std::move(task));
  if (*entry == nullptr || (*entry)->task != task) *entry = std::make_shared<KnownTask>(task);
  return *entry;
}

}  // namespace symbolizer::server

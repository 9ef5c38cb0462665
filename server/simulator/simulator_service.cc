#include "server/simulator/simulator_service.h"

#include <memory>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "proto/convert/convert.h"
#include "server/common/deadline.h"
#include "server/common/metrics.h"
#include "server/common/status.h"

namespace symbolizer::server {
namespace {

// More parents than any sane batch; guards the allocation below against a hostile count.
constexpr uint32_t kMaxExpandStates = 1u << 20;

absl::StatusOr<std::shared_ptr<const sim::WorldTask>> TaskOf(sim::Simulator& simulator,
                                                             const v1::TaskSpec& spec) {
  if (spec.world().empty()) return absl::InvalidArgumentError("task spec has no world");
  return simulator.Task(convert::FromProto(spec));
}

absl::Status DoReset(sim::Simulator& simulator, const Deadline& deadline,
                     const v1::ResetRequest& request, v1::ResetResponse& response) {
  if (request.spec().world().empty()) return absl::InvalidArgumentError("task spec has no world");
  SYM_ASSIGN_OR_RETURN(ResetResult result,
                       simulator.Reset(convert::FromProto(request.spec()), request.render(),
                                       deadline));
  convert::ToProto(result.info, response.mutable_info());
  if (result.observation) convert::ToProto(*result.observation, response.mutable_observation());
  response.set_completed_problem_pddl(std::move(result.completed_problem_pddl));
  return absl::OkStatus();
}

absl::Status DoStep(const sim::WorldTask& task, const v1::StepRequest& request,
                    v1::StepResponse& response) {
  const TaskInfo& info = task.info();
  SYM_ASSIGN_OR_RETURN(State state,
                       convert::FromProto(request.state(), info.words_per_state(), &info));
  ActionId action = 0;
  switch (request.action_ref_case()) {
    case v1::StepRequest::kActionId:
      action = request.action_id();
      if (action >= info.actions.size()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "action id ", action, " is outside the ", info.actions.size(), "-action space"));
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

absl::Status DoExpand(const sim::WorldTask& task, const v1::ExpandRequest& request,
                      v1::ExpandResponse& response) {
  const size_t words = task.info().words_per_state();
  const uint32_t n = request.num_states();
  if (n > kMaxExpandStates) {
    return absl::InvalidArgumentError(
        absl::StrCat("expand batch of ", n, " states exceeds the limit of ", kMaxExpandStates));
  }
  if (request.snapshots_size() != 0 && static_cast<uint32_t>(request.snapshots_size()) != n) {
    return absl::InvalidArgumentError(absl::StrCat("expand request has ", request.snapshots_size(),
                                                   " snapshots for ", n, " states"));
  }
  std::vector<uint64_t> bits;
  SYM_RETURN_IF_ERROR(convert::ReadBits(request.bits(), size_t{n} * words, "expand request", &bits));
  std::vector<StateView> views;
  views.reserve(n);
  for (uint32_t i = 0; i < n; ++i) {
    views.push_back(StateView{
        absl::Span<const uint64_t>(bits.data() + size_t{i} * words, words),
        request.snapshots_size() == 0 ? absl::string_view() : absl::string_view(request.snapshots(i))});
  }
  ExpandResult result;
  result.Clear(words);
  SYM_RETURN_IF_ERROR(task.Expand(views, result));
  Metrics::Get().RecordExpand(n, static_cast<int64_t>(result.num_successors()));
  convert::ToProto(result, &response);
  return absl::OkStatus();
}

absl::Status DoRender(sim::Simulator& simulator, const v1::RenderRequest& request,
                      v1::RenderResponse& response) {
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const sim::WorldTask> task,
                       TaskOf(simulator, request.spec()));
  const TaskInfo& info = task->info();
  SYM_ASSIGN_OR_RETURN(State state,
                       convert::FromProto(request.state(), info.words_per_state(), &info));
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
  SYM_ASSIGN_OR_RETURN(Observation observation, task->Render(state.view(), options));
  convert::ToProto(observation, response.mutable_observation());
  return absl::OkStatus();
}

absl::Status DoGroundTruth(sim::Simulator& simulator, const v1::GroundTruthRequest& request,
                           v1::GroundTruthResponse& response) {
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const sim::WorldTask> task,
                       TaskOf(simulator, request.spec()));
  const TaskInfo& info = task->info();
  SYM_ASSIGN_OR_RETURN(State state,
                       convert::FromProto(request.state(), info.words_per_state(), &info));
  convert::ToProtoList(info.objects, response.mutable_objects());
  convert::ToProtoList(task->GroundTruth(state.view()), response.mutable_atoms());
  return absl::OkStatus();
}

}  // namespace

grpc::Status SimulatorServiceImpl::ListWorlds(grpc::ServerContext*, const v1::ListWorldsRequest*,
                                              v1::ListWorldsResponse* response) {
  for (const sim::WorldEntry* entry : simulator_.registry().List()) {
    v1::WorldInfo* world = response->add_worlds();
    world->set_name(entry->name);
    world->set_description(entry->description);
  }
  return grpc::Status::OK;
}

grpc::Status SimulatorServiceImpl::Reset(grpc::ServerContext* context,
                                         const v1::ResetRequest* request,
                                         v1::ResetResponse* response) {
  return ToGrpcStatus(DoReset(simulator_, DeadlineFromContext(*context), *request, *response));
}

grpc::Status SimulatorServiceImpl::Step(grpc::ServerContext*, const v1::StepRequest* request,
                                        v1::StepResponse* response) {
  absl::StatusOr<std::shared_ptr<const sim::WorldTask>> task =
      TaskFor(request->spec(), request->task_key());
  if (!task.ok()) return ToGrpcStatus(task.status());
  return ToGrpcStatus(DoStep(**task, *request, *response));
}

grpc::Status SimulatorServiceImpl::Expand(grpc::ServerContext* context,
                                          const v1::ExpandRequest* request,
                                          v1::ExpandResponse* response) {
  // A sub-batch whose caller has gone (cancelled, or failed over elsewhere) is not worth computing.
  if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "expand cancelled");
  absl::StatusOr<std::shared_ptr<const sim::WorldTask>> task =
      TaskFor(request->spec(), request->task_key());
  if (!task.ok()) return ToGrpcStatus(task.status());
  return ToGrpcStatus(DoExpand(**task, *request, *response));
}

absl::StatusOr<std::shared_ptr<const sim::WorldTask>> SimulatorServiceImpl::TaskFor(
    const v1::TaskSpec& spec, const std::string& task_key) {
  if (spec.world().empty()) {
    if (task_key.empty()) return absl::InvalidArgumentError("task spec has no world");
    if (std::shared_ptr<const sim::WorldTask> task = FindKey(task_key)) return task;
    return absl::FailedPreconditionError(
        "this simulator replica does not know the task key; resend the call with its spec");
  }
  if (task_key.empty()) return TaskOf(simulator_, spec);
  if (convert::TaskKey(spec) != task_key) {
    return absl::InvalidArgumentError("task_key does not match the task spec");
  }
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const sim::WorldTask> task, TaskOf(simulator_, spec));
  RememberKey(task_key, task);
  return task;
}

std::shared_ptr<const sim::WorldTask> SimulatorServiceImpl::FindKey(const std::string& key) {
  absl::MutexLock lock(&mu_);
  auto it = keys_.find(key);
  if (it == keys_.end()) return nullptr;
  keys_lru_.splice(keys_lru_.begin(), keys_lru_, it->second);
  return it->second->second;
}

void SimulatorServiceImpl::RememberKey(const std::string& key,
                                       std::shared_ptr<const sim::WorldTask> task) {
  absl::MutexLock lock(&mu_);
  auto it = keys_.find(key);
  if (it != keys_.end()) {
    it->second->second = std::move(task);
    keys_lru_.splice(keys_lru_.begin(), keys_lru_, it->second);
    return;
  }
  keys_lru_.emplace_front(key, std::move(task));
  keys_[key] = keys_lru_.begin();
  while (keys_lru_.size() > key_capacity_) {
    keys_.erase(keys_lru_.back().first);
    keys_lru_.pop_back();
  }
}

grpc::Status SimulatorServiceImpl::Render(grpc::ServerContext*, const v1::RenderRequest* request,
                                          v1::RenderResponse* response) {
  return ToGrpcStatus(DoRender(simulator_, *request, *response));
}

grpc::Status SimulatorServiceImpl::GroundTruth(grpc::ServerContext*,
                                               const v1::GroundTruthRequest* request,
                                               v1::GroundTruthResponse* response) {
  return ToGrpcStatus(DoGroundTruth(simulator_, *request, *response));
}

}  // namespace symbolizer::server

#include "sim/simulator.h"

#include <mutex>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/util/lru_cache.h"
#include "core/util/status_macros.h"
#include "sim/world/local_successor_generator.h"

namespace symbolizer::sim {
namespace {

absl::Status CheckDeadline(const Deadline& deadline, absl::string_view what) {
  if (deadline.Expired()) {
    return absl::DeadlineExceededError(absl::StrCat("deadline passed before ", what));
  }
  return absl::OkStatus();
}

}  // namespace

// Compiled tasks by spec, least recently used out. The fingerprint is only the hash: a hit also
// compares the full spec, so two specs that collide never share a task.
class Simulator::Cache {
 public:
  explicit Cache(size_t capacity) : tasks_(capacity) {}

  std::shared_ptr<const WorldTask> Find(const TaskSpec& spec) {
    std::lock_guard<std::mutex> lock(mu_);
    const std::shared_ptr<const WorldTask>* task = tasks_.Find(spec);
    return task != nullptr ? *task : nullptr;
  }

  // Inserts `task` unless another thread compiled the same spec meanwhile; returns the cached
  // one, so all callers share a single compiled task.
  std::shared_ptr<const WorldTask> Insert(const TaskSpec& spec,
                                          std::shared_ptr<const WorldTask> task) {
    std::lock_guard<std::mutex> lock(mu_);
    const std::shared_ptr<const WorldTask>* cached = tasks_.FindOrInsert(spec, task);
    return cached != nullptr ? *cached : task;
  }

 private:
  struct Fingerprint {
    size_t operator()(const TaskSpec& spec) const { return spec.Fingerprint(); }
  };
  std::mutex mu_;
  LruCache<TaskSpec, std::shared_ptr<const WorldTask>, Fingerprint> tasks_;
};

Simulator::Simulator(const WorldRegistry& registry, size_t cache_capacity, TaskLimits limits,
                     absl::Duration max_compile_time, size_t expand_batch)
    : registry_(registry),
      limits_(limits),
      max_compile_time_(max_compile_time),
      expand_batch_(expand_batch < 1 ? 1 : expand_batch),
      cache_(std::make_unique<Cache>(cache_capacity)) {}

Simulator::~Simulator() = default;

absl::StatusOr<std::shared_ptr<const WorldTask>> Simulator::Task(const TaskSpec& spec,
                                                                 const StopToken& stop) {
  if (std::shared_ptr<const WorldTask> hit = cache_->Find(spec)) return hit;
  SYM_ASSIGN_OR_RETURN(const World* world, registry_.Find(spec.world));
  SYM_RETURN_IF_ERROR(stop.Check("waiting to compile the task"));
  // Compile outside the lock: compiling can take a while and must not block other tasks. It
  // stops at the caller's deadline or at the compile-time limit, whichever comes first.
  const Deadline limit = Deadline::In(max_compile_time_);
  CompileBudget budget{stop, limits_};
  budget.stop.deadline = stop.deadline.Min(limit);
  absl::StatusOr<std::shared_ptr<const WorldTask>> task = world->Compile(spec, budget);
  if (!task.ok()) {
    if (task.status().code() == absl::StatusCode::kDeadlineExceeded && !stop.deadline.Expired()) {
      return absl::ResourceExhaustedError(
          absl::StrCat("compiling the task takes longer than the limit of ",
                       absl::FormatDuration(max_compile_time_), " (--max_compile_seconds)"));
    }
    return task.status();
  }
  if (*task == nullptr) {
    return absl::InternalError(absl::StrCat("world '", spec.world, "' compiled a null task"));
  }
  return cache_->Insert(spec, *std::move(task));
}

absl::StatusOr<ResetResult> Simulator::Reset(const TaskSpec& spec, bool render,
                                             const CallContext& call) {
  return Reset(spec, render, StopToken{call.deadline, nullptr});
}

absl::StatusOr<ResetResult> Simulator::Reset(const TaskSpec& spec, bool render,
                                             const StopToken& stop) {
  SYM_RETURN_IF_ERROR(CheckDeadline(stop.deadline, "reset"));
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const WorldTask> task, Task(spec, stop));
  ResetResult result;
  result.info = task->info();
  result.completed_problem_pddl = task->CompletedProblemPddl();
  if (render) {
    SYM_RETURN_IF_ERROR(CheckDeadline(stop.deadline, "rendering the initial state"));
    SYM_ASSIGN_OR_RETURN(Observation observation,
                         task->Render(result.info.initial.view(), RenderOptions{}));
    result.observation = std::move(observation);
  }
  return result;
}

absl::StatusOr<std::unique_ptr<SuccessorGenerator>> Simulator::Successors(
    const TaskSpec& spec, const CallContext& call, const CancellationFlag* cancel) {
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const WorldTask> task,
                       Task(spec, StopToken::Of(call.deadline, cancel)));
  return std::unique_ptr<SuccessorGenerator>(std::make_unique<LocalSuccessorGenerator>(
      std::move(task), call.deadline, cancel, expand_batch_));
}

absl::StatusOr<std::optional<State>> Simulator::Step(const TaskSpec& spec, const State& state,
                                                     ActionId action, const CallContext& call) {
  SYM_RETURN_IF_ERROR(CheckDeadline(call.deadline, "step"));
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const WorldTask> task,
                       Task(spec, StopToken{call.deadline, nullptr}));
  const TaskInfo& info = task->info();
  if (state.bits.size() != info.words_per_state()) {
    return absl::InvalidArgumentError(absl::StrCat("state has ", state.bits.size(),
                                                   " words; the task's states have ",
                                                   info.words_per_state()));
  }
  if (action >= info.actions.size()) {
    return absl::InvalidArgumentError(absl::StrCat("action id ", action, " is outside the ",
                                                   info.actions.size(), "-action space"));
  }
  return task->Step(state.view(), action);
}

absl::StatusOr<Observation> Simulator::Render(const TaskSpec& spec, const State& state,
                                              const CallContext& call) {
  SYM_RETURN_IF_ERROR(CheckDeadline(call.deadline, "render"));
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const WorldTask> task,
                       Task(spec, StopToken{call.deadline, nullptr}));
  if (state.bits.size() != task->info().words_per_state()) {
    return absl::InvalidArgumentError(absl::StrCat("state has ", state.bits.size(),
                                                   " words; the task's states have ",
                                                   task->info().words_per_state()));
  }
  return task->Render(state.view(), RenderOptions{});
}

absl::StatusOr<std::string> Simulator::BuiltinDomain(const std::string& world, const CallContext&) {
  SYM_ASSIGN_OR_RETURN(const World* found, registry_.Find(world.empty() ? "pddl" : world));
  return std::string(found->BuiltinDomain());
}

}  // namespace symbolizer::sim

#include "sim/world/local_successor_generator.h"

#include <utility>

#include "absl/strings/str_cat.h"

namespace symbolizer::sim {

LocalSuccessorGenerator::LocalSuccessorGenerator(std::shared_ptr<const WorldTask> task,
                                                 Deadline deadline, const CancellationFlag* cancel,
                                                 size_t preferred_batch)
    : task_(std::move(task)),
      deadline_(deadline),
      cancel_(cancel),
      preferred_batch_(preferred_batch == 0 ? 1 : preferred_batch) {}

absl::Status LocalSuccessorGenerator::Expand(absl::Span<const StateView> states,
                                             ExpandResult& out) {
  if (cancel_ != nullptr && cancel_->cancelled()) {
    return absl::CancelledError("successor generation cancelled");
  }
  if (deadline_.Expired()) {
    return absl::DeadlineExceededError("deadline passed before successor generation");
  }
  const size_t words = task_->info().words_per_state();
  for (size_t i = 0; i < states.size(); ++i) {
    if (states[i].bits.size() != words) {
      return absl::InvalidArgumentError(absl::StrCat("state ", i, " has ", states[i].bits.size(),
                                                     " words; the task's states have ", words));
    }
  }
  return task_->Expand(states, out);
}

}  // namespace symbolizer::sim

// The in-process SuccessorGenerator: expands straight through a compiled WorldTask, with no
// transport in between. It shares ownership of the task, so it stays valid even if the
// simulator's cache evicts that task mid-search; it honours a deadline and a cancellation flag,
// checked on every call, so a search over it stops like one over the remote generator.
#ifndef SYMBOLIZER_SIM_WORLD_LOCAL_SUCCESSOR_GENERATOR_H_
#define SYMBOLIZER_SIM_WORLD_LOCAL_SUCCESSOR_GENERATOR_H_

#include <cstddef>
#include <memory>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "core/successor/successor_generator.h"
#include "core/util/deadline.h"
#include "sim/world/world.h"

namespace symbolizer::sim {

class LocalSuccessorGenerator : public SuccessorGenerator {
 public:
  // `cancel` may be null; when set it must outlive the generator.
  LocalSuccessorGenerator(std::shared_ptr<const WorldTask> task,
                          Deadline deadline = Deadline::Infinite(),
                          const CancellationFlag* cancel = nullptr, size_t preferred_batch = 1);

  // CANCELLED / DEADLINE_EXCEEDED once told to stop; INVALID_ARGUMENT for a state of the wrong
  // size; otherwise whatever the world's Expand returns.
  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) override;
  size_t preferred_batch() const override { return preferred_batch_; }

  const WorldTask& task() const { return *task_; }

 private:
  std::shared_ptr<const WorldTask> task_;
  Deadline deadline_;
  const CancellationFlag* cancel_;
  size_t preferred_batch_;
};

}  // namespace symbolizer::sim

#endif  // SYMBOLIZER_SIM_WORLD_LOCAL_SUCCESSOR_GENERATOR_H_

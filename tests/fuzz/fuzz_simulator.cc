// A malicious simulator, as the planner meets it: arbitrary ResetResponse, ExpandResponse and
// StepResponse bytes go through the planner's decoding (the checks RemoteSimulator applies to
// every reply) and, where they pass, into a few steps of a real search, whose tables are sized
// by the task the Reset reply described. Input: byte 0 picks the engine and byte 1 the reply
// forms; then length-prefixed messages (a little-endian 16-bit length each): the ResetResponse
// first, then one ExpandResponse per Expand call the search makes, then a StepResponse.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/search/search.h"
#include "proto/convert/convert.h"
#include "symbolizer/v1/simulator.pb.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

using namespace symbolizer;

// The next length-prefixed message of the input, or nullopt at its end.
class Messages {
 public:
  explicit Messages(absl::string_view bytes) : rest_(bytes) {}
  template <typename Message>
  bool Next(Message& message) {
    if (rest_.size() < 2) return false;
    const size_t n = static_cast<uint8_t>(rest_[0]) | size_t{static_cast<uint8_t>(rest_[1])} << 8;
    rest_.remove_prefix(2);
    const absl::string_view bytes = rest_.substr(0, n);
    rest_.remove_prefix(bytes.size());
    return message.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()));
  }

 private:
  absl::string_view rest_;
};

// Successors from the input's Expand replies, decoded as RemoteSimulator decodes them.
class HostileSuccessors : public SuccessorGenerator {
 public:
  HostileSuccessors(Messages& messages, const convert::TaskBounds& task, bool flips)
      : messages_(messages), task_(task), flips_(flips) {}
  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) override {
    v1::ExpandResponse reply;
    if (!messages_.Next(reply)) return absl::UnavailableError("the simulator went away");
    out.Clear(task_.words_per_state());
    out.budget.max_successors = 4096;  // a fuzz run's memory, not the service's
    out.budget.max_bytes = 1 << 20;
    return convert::AppendFromProto(reply, states.size(), task_, out,
                                    flips_ ? states : absl::Span<const StateView>());
  }
  size_t preferred_batch() const override { return 4; }

 private:
  Messages& messages_;
  const convert::TaskBounds task_;
  const bool flips_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  static const char* const kEngines[] = {"bfws", "gbfs-novelty", "iw1", "astar", "symbolizer"};
  const char* engine = kEngines[data[0] % 5];
  const bool flips = data[1] % 2 == 0;
  Messages messages(fuzz::Bytes(data + 2, size - 2));

  v1::ResetResponse reset;
  if (!messages.Next(reset)) return 0;
  absl::StatusOr<TaskInfo> info = convert::FromProto(reset.info());
  if (!info.ok() || info->atoms.size() > 4096 || info->actions.size() > 4096) return 0;
  const convert::TaskBounds bounds = convert::BoundsOf(*info);

  HostileSuccessors successors(messages, bounds, flips);
  SearchControl control;
  control.budget.max_expansions = 64;
  (void)RunSearch(engine, {}, *info, successors, control);

  v1::StepResponse step;
  if (messages.Next(step) && step.applicable()) {
    absl::StatusOr<State> next = convert::FromProto(step.next(), bounds.words_per_state());
    if (next.ok() && convert::CheckState(next->view(), bounds, "step reply").ok()) {
      (void)info->AtomsOf(next->view());
      (void)info->IsGoal(next->view());
    }
  }
  return 0;
}

// Converters between core value types and symbolizer.v1 messages. The only place that knows both
// shapes, so core stays transport-free and the service adapters stay thin. Links libprotobuf,
// never grpc++. Conversions that can meet malformed input (states of the wrong size, ids out of
// range) return a Status; the rest cannot fail.
#ifndef SYMBOLIZER_PROTO_CONVERT_CONVERT_H_
#define SYMBOLIZER_PROTO_CONVERT_CONVERT_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"
#include "core/planner/planner.h"
#include "core/registry/options.h"
#include "core/search/search.h"
#include "core/successor/successor_generator.h"
#include "core/task/atom.h"
#include "core/task/observation.h"
#include "core/task/state.h"
#include "core/task/task.h"
#include "core/task/vocabulary.h"
#include "symbolizer/v1/common.pb.h"
#include "symbolizer/v1/grounding.pb.h"
#include "symbolizer/v1/planner.pb.h"
#include "symbolizer/v1/simulator.pb.h"

namespace symbolizer::convert {

// --- Names and vocabulary (cannot fail; empty type names read as "object"). ---
// A registered component's option schema (EngineInfo.options, WorldInfo.options).
void ToProto(const OptionSpec& in, v1::OptionInfo* out);
OptionSpec FromProto(const v1::OptionInfo& in);
void ToProto(const Object& in, v1::Object* out);
Object FromProto(const v1::Object& in);
void ToProto(const Atom& in, v1::Atom* out);
Atom FromProto(const v1::Atom& in);
void ToProto(const GroundAction& in, v1::Action* out);
GroundAction FromProto(const v1::Action& in);
void ToProto(const Vocabulary& in, v1::Vocabulary* out);
Vocabulary FromProto(const v1::Vocabulary& in);

// Repeated-field helpers.
template <typename Core, typename Proto>
void ToProtoList(const std::vector<Core>& in, google::protobuf::RepeatedPtrField<Proto>* out) {
  out->Reserve(out->size() + static_cast<int>(in.size()));
  for (const Core& c : in) ToProto(c, out->Add());
}
template <typename Core, typename Proto>
std::vector<Core> FromProtoList(const google::protobuf::RepeatedPtrField<Proto>& in) {
  std::vector<Core> out;
  out.reserve(static_cast<size_t>(in.size()));
  for (const Proto& p : in) out.push_back(FromProto(p));
  return out;
}
std::vector<Object> ObjectsFromProto(const google::protobuf::RepeatedPtrField<v1::Object>& in);
std::vector<Atom> AtomsFromProto(const google::protobuf::RepeatedPtrField<v1::Atom>& in);
std::vector<GroundAction> ActionsFromProto(
    const google::protobuf::RepeatedPtrField<v1::Action>& in);

// --- Packed bits: little-endian 64-bit words, concatenated. ---
// Appends the words to `out`.
void AppendBits(absl::Span<const uint64_t> words, std::string* out);
// Appends `num_words` words read from `bytes` (which must hold exactly that many) to `out`.
// INVALID_ARGUMENT naming `what` when the size is wrong.
absl::Status ReadBits(absl::string_view bytes, size_t num_words, absl::string_view what,
                      std::vector<uint64_t>* out);

// --- States. ---
// Bits and snapshot only.
void ToProto(StateView in, v1::State* out);
// Also fills the readable atoms from `info`.
void ToProtoWithAtoms(const TaskInfo& info, StateView in, v1::State* out);
// A state of `words_per_state` words. When `bits` is empty but readable atoms are given, the
// state is built from the atoms with `info` (nullptr: INVALID_ARGUMENT).
absl::StatusOr<State> FromProto(const v1::State& in, size_t words_per_state,
                                const TaskInfo* info = nullptr);

// --- Observations. ---
void ToProto(const Observation& in, v1::Observation* out);
Observation FromProto(const v1::Observation& in);
// RESOURCE_EXHAUSTED when the observation's image and text are over kMaxObservationBytes.
absl::Status CheckObservationSize(const v1::Observation& in);

// --- Tasks. ---
void ToProto(const TaskSpec& in, v1::TaskSpec* out);
TaskSpec FromProto(const v1::TaskSpec& in);
// The task's content key on the wire (ExpandRequest.task_key): SHA-256 over the four fields,
// each preceded by its length, so the same spec has the same key in every process.
std::string TaskKey(const TaskSpec& spec);
std::string TaskKey(const v1::TaskSpec& spec);
void ToProto(const TaskInfo& in, v1::TaskInfo* out);
// Checks goal ids and the initial state's size, and builds the name index.
absl::StatusOr<TaskInfo> FromProto(const v1::TaskInfo& in);

// --- Successors. ---
void ToProto(const ExpandResult& in, v1::ExpandResponse* out);
// Appends `in`'s parents after those already in `out` (whose words_per_state must match): how
// the simulator builds a reply chunk by chunk, checking its size as it grows. Given `parents`
// (`in`'s parent states, in order), successors go into `flips` against them instead of `bits`.
void AppendToProto(const ExpandResult& in, v1::ExpandResponse* out,
                   absl::Span<const StateView> parents = {});

// What a replica's replies about one task must fit. The planner trusts no replica: every field
// of a reply is checked against the task before it reaches the search, whose tables are sized
// by these counts.
struct TaskBounds {
  size_t num_atoms = 0;
  size_t num_actions = 0;
  size_t words_per_state() const { return WordsForAtoms(num_atoms); }
};
inline TaskBounds BoundsOf(const TaskInfo& info) {
  return TaskBounds{info.atoms.size(), info.actions.size()};
}
// INVALID_ARGUMENT naming `what` unless `state` has the task's words with the padding clear.
absl::Status CheckState(StateView state, const TaskBounds& task, absl::string_view what);

// Checks that offsets, action ids, bits (padding included) and snapshots are consistent with
// `num_parents` parents of `task`, and that the successors fit `out.budget`. Clears `out` first.
absl::Status FromProto(const v1::ExpandResponse& in, size_t num_parents, const TaskBounds& task,
                       ExpandResult& out);
// The same checks, but appends the reply's parents after those already in `out` (whose
// words_per_state must be set): how sub-batches answered by several replicas are merged back in
// order. A reply in `flips` needs its `parents` (the request's states, in order) and may flip
// only the task's atoms. On error `out` may hold part of the reply.
absl::Status AppendFromProto(const v1::ExpandResponse& in, size_t num_parents,
                             const TaskBounds& task, ExpandResult& out,
                             absl::Span<const StateView> parents = {});

// --- Search. ---
void ToProto(const Budget& in, v1::Budget* out);
Budget FromProto(const v1::Budget& in);
void ToProto(const SearchStats& in, v1::SearchStats* out);
SearchStats FromProto(const v1::SearchStats& in);
v1::Outcome ToProto(SearchOutcome in);
// INVALID_ARGUMENT for OUTCOME_UNSPECIFIED and unknown values.
absl::StatusOr<SearchOutcome> FromProto(v1::Outcome in);
// "SOLVED", "UNSOLVABLE", ... (the enum value name without its OUTCOME_ prefix).
std::string OutcomeName(v1::Outcome in);
void ToProto(const SearchProgress& in, v1::PlanProgress* out);
SearchProgress FromProto(const v1::PlanProgress& in);
void ToProto(const GroundingUsage& in, v1::GroundingUsage* out);
GroundingUsage FromProto(const v1::GroundingUsage& in);
void ToProto(const GrounderDescription& in, v1::DescribeGrounderResponse* out);
GrounderDescription FromProto(const v1::DescribeGrounderResponse& in);

// --- Planning. ---
// The request's budget is not part of core's PlanRequest (it goes into SearchControl).
void ToProto(const PlanRequest& in, const Budget& budget, v1::PlanRequest* out);
// INVALID_ARGUMENT for a request without a start; RESOURCE_EXHAUSTED for PDDL and options over
// kMaxSpecBytes together.
absl::StatusOr<PlanRequest> FromProto(const v1::PlanRequest& in);
void ToProto(const PlanResult& in, v1::PlanResponse* out);
absl::StatusOr<PlanResult> FromProto(const v1::PlanResponse& in);

}  // namespace symbolizer::convert

#endif  // SYMBOLIZER_PROTO_CONVERT_CONVERT_H_

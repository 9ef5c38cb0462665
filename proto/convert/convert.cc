#include "proto/convert/convert.h"

#include <bit>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "core/util/status_macros.h"
#include "google/protobuf/io/coded_stream.h"
#include "openssl/evp.h"

namespace symbolizer::convert {
namespace {

std::string TypeOrRoot(const std::string& type) {
  return type.empty() ? std::string(kRootType) : type;
}

void ToProto(const Parameter& in, v1::Parameter* out) {
  out->set_name(in.name);
  out->set_type(in.type);
}

std::vector<Parameter> ParamsFromProto(
    const google::protobuf::RepeatedPtrField<v1::Parameter>& in) {
  std::vector<Parameter> out;
  out.reserve(in.size());
  for (const v1::Parameter& p : in) out.push_back(Parameter{p.name(), TypeOrRoot(p.type())});
  return out;
}

std::vector<std::string> Strings(const google::protobuf::RepeatedPtrField<std::string>& in) {
  return std::vector<std::string>(in.begin(), in.end());
}

}  // namespace

namespace {
constexpr std::pair<OptionSpec::Type, const char*> kOptionTypes[] = {
    {OptionSpec::Type::kInt, "int"},       {OptionSpec::Type::kDouble, "double"},
    {OptionSpec::Type::kBool, "bool"},     {OptionSpec::Type::kString, "string"},
    {OptionSpec::Type::kChoice, "choice"}, {OptionSpec::Type::kObject, "object"}};
}  // namespace

void ToProto(const OptionSpec& in, v1::OptionInfo* out) {
  for (const auto& [type, name] : kOptionTypes) {
    if (type == in.type) out->set_type(name);
  }
  out->set_name(in.name);
  out->set_doc(in.doc);
  out->set_default_value(in.default_text);
  out->set_min(in.min);
  out->set_max(in.max);
  for (const std::string& c : in.choices) out->add_choices(c);
}

OptionSpec FromProto(const v1::OptionInfo& in) {
  OptionSpec out;
  for (const auto& [type, name] : kOptionTypes) {
    if (in.type() == name) out.type = type;
  }
  out.name = in.name();
  out.doc = in.doc();
  out.default_text = in.default_value();
  out.min = in.min();
  out.max = in.max();
  out.int_min = IntBoundOf(in.min());
  out.int_max = IntBoundOf(in.max());
  out.choices.assign(in.choices().begin(), in.choices().end());
  return out;
}

void ToProto(const Object& in, v1::Object* out) {
  out->set_name(in.name);
  out->set_type(in.type);
}
Object FromProto(const v1::Object& in) { return Object{in.name(), TypeOrRoot(in.type())}; }

void ToProto(const Atom& in, v1::Atom* out) {
  out->set_predicate(in.predicate);
  out->mutable_args()->Assign(in.args.begin(), in.args.end());
  out->set_negated(in.negated);
}
Atom FromProto(const v1::Atom& in) {
  return Atom{in.predicate(), Strings(in.args()), in.negated()};
}

void ToProto(const GroundAction& in, v1::Action* out) {
  out->set_name(in.name);
  out->mutable_args()->Assign(in.args.begin(), in.args.end());
}
GroundAction FromProto(const v1::Action& in) { return GroundAction{in.name(), Strings(in.args())}; }

void ToProto(const Vocabulary& in, v1::Vocabulary* out) {
  out->set_domain_name(in.domain_name);
  for (const TypeDef& t : in.types) {
    v1::TypeDef* p = out->add_types();
    p->set_name(t.name);
    p->mutable_parents()->Assign(t.parents.begin(), t.parents.end());
  }
  for (const PredicateDef& d : in.predicates) {
    v1::PredicateDef* p = out->add_predicates();
    p->set_name(d.name);
    for (const Parameter& param : d.params) ToProto(param, p->add_params());
  }
  for (const ActionDef& d : in.actions) {
    v1::ActionDef* p = out->add_actions();
    p->set_name(d.name);
    for (const Parameter& param : d.params) ToProto(param, p->add_params());
  }
  ToProtoList(in.constants, out->mutable_constants());
}

Vocabulary FromProto(const v1::Vocabulary& in) {
  Vocabulary out;
  out.domain_name = in.domain_name();
  for (const v1::TypeDef& t : in.types())
    out.types.push_back(TypeDef{t.name(), Strings(t.parents())});
  for (const v1::PredicateDef& d : in.predicates()) {
    out.predicates.push_back(PredicateDef{d.name(), ParamsFromProto(d.params())});
  }
  for (const v1::ActionDef& d : in.actions()) {
    out.actions.push_back(ActionDef{d.name(), ParamsFromProto(d.params())});
  }
  out.constants = ObjectsFromProto(in.constants());
  return out;
}

std::vector<Object> ObjectsFromProto(const google::protobuf::RepeatedPtrField<v1::Object>& in) {
  std::vector<Object> out;
  out.reserve(in.size());
  for (const v1::Object& o : in) out.push_back(FromProto(o));
  return out;
}
std::vector<Atom> AtomsFromProto(const google::protobuf::RepeatedPtrField<v1::Atom>& in) {
  std::vector<Atom> out;
  out.reserve(in.size());
  for (const v1::Atom& a : in) out.push_back(FromProto(a));
  return out;
}
std::vector<GroundAction> ActionsFromProto(
    const google::protobuf::RepeatedPtrField<v1::Action>& in) {
  std::vector<GroundAction> out;
  out.reserve(in.size());
  for (const v1::Action& a : in) out.push_back(FromProto(a));
  return out;
}

void AppendBits(absl::Span<const uint64_t> words, std::string* out) {
  const size_t start = out->size();
  out->resize(start + words.size() * 8);
  char* dst = out->data() + start;
  if constexpr (std::endian::native == std::endian::little) {
    if (!words.empty()) std::memcpy(dst, words.data(), words.size() * 8);
  } else {
    for (size_t w = 0; w < words.size(); ++w) {
      for (int b = 0; b < 8; ++b) dst[w * 8 + b] = static_cast<char>((words[w] >> (8 * b)) & 0xff);
    }
  }
}

absl::Status ReadBits(absl::string_view bytes, size_t num_words, absl::string_view what,
                      std::vector<uint64_t>* out) {
  if (bytes.size() != num_words * 8) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " has ", bytes.size(), " bytes of bits, expected ", num_words * 8));
  }
  const size_t start = out->size();
  out->resize(start + num_words);
  if constexpr (std::endian::native == std::endian::little) {
    if (num_words > 0) std::memcpy(out->data() + start, bytes.data(), num_words * 8);
  } else {
    for (size_t w = 0; w < num_words; ++w) {
      uint64_t v = 0;
      for (int b = 0; b < 8; ++b) {
        v |= uint64_t{static_cast<unsigned char>(bytes[w * 8 + b])} << (8 * b);
      }
      (*out)[start + w] = v;
    }
  }
  return absl::OkStatus();
}

void ToProto(StateView in, v1::State* out) {
  out->clear_bits();
  AppendBits(in.bits, out->mutable_bits());
  out->set_snapshot(std::string(in.snapshot));
}

void ToProtoWithAtoms(const TaskInfo& info, StateView in, v1::State* out) {
  ToProto(in, out);
  out->clear_atoms();
  ToProtoList(info.AtomsOf(in), out->mutable_atoms());
}

absl::StatusOr<State> FromProto(const v1::State& in, size_t words_per_state, const TaskInfo* info) {
  if (in.bits().empty() && in.atoms_size() > 0) {
    if (info == nullptr) return absl::InvalidArgumentError("state given by atoms needs its task");
    SYM_ASSIGN_OR_RETURN(State state, info->StateFromAtoms(AtomsFromProto(in.atoms())));
    state.snapshot = in.snapshot();
    return state;
  }
  State state;
  SYM_RETURN_IF_ERROR(ReadBits(in.bits(), words_per_state, "state", &state.bits));
  state.snapshot = in.snapshot();
  return state;
}

void ToProto(const Observation& in, v1::Observation* out) {
  out->set_image(in.image);
  out->set_mime_type(in.mime_type);
  out->set_text(in.text);
  if (in.truth) {
    v1::GroundTruth* t = out->mutable_truth();
    ToProtoList(in.truth->objects, t->mutable_objects());
    ToProtoList(in.truth->atoms, t->mutable_atoms());
    ToProtoList(in.truth->goal, t->mutable_goal());
    t->set_goal_text(in.truth->goal_text);
  }
}

Observation FromProto(const v1::Observation& in) {
  Observation out;
  out.image = in.image();
  out.mime_type = in.mime_type();
  out.text = in.text();
  if (in.has_truth()) {
    out.truth =
        GroundTruth{ObjectsFromProto(in.truth().objects()), AtomsFromProto(in.truth().atoms()),
                    AtomsFromProto(in.truth().goal()), in.truth().goal_text()};
  }
  return out;
}

void ToProto(const TaskSpec& in, v1::TaskSpec* out) {
  out->set_world(in.world);
  out->set_domain_pddl(in.domain_pddl);
  out->set_problem_pddl(in.problem_pddl);
  out->set_options_json(in.options_json);
}
absl::Status CheckObservationSize(const v1::Observation& in) {
  const size_t bytes = in.image().size() + in.text().size();
  if (bytes <= kMaxObservationBytes) return absl::OkStatus();
  return absl::ResourceExhaustedError(absl::StrCat("an observation of ", bytes,
                                                   " bytes is larger than the limit of ",
                                                   kMaxObservationBytes, " bytes"));
}

TaskSpec FromProto(const v1::TaskSpec& in) {
  return TaskSpec{in.world(), in.domain_pddl(), in.problem_pddl(), in.options_json()};
}

namespace {
std::string TaskKeyOf(absl::string_view world, absl::string_view domain, absl::string_view problem,
                      absl::string_view options) {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  for (absl::string_view field : {world, domain, problem, options}) {
    unsigned char length[8];
    for (int b = 0; b < 8; ++b)
      length[b] = static_cast<unsigned char>(uint64_t{field.size()} >> (8 * b));
    EVP_DigestUpdate(ctx, length, sizeof(length));
    EVP_DigestUpdate(ctx, field.data(), field.size());
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  EVP_DigestFinal_ex(ctx, digest, &size);
  EVP_MD_CTX_free(ctx);
  return std::string(reinterpret_cast<const char*>(digest), size);
}
}  // namespace

std::string TaskKey(const TaskSpec& spec) {
  return TaskKeyOf(spec.world, spec.domain_pddl, spec.problem_pddl, spec.options_json);
}
std::string TaskKey(const v1::TaskSpec& spec) {
  return TaskKeyOf(spec.world(), spec.domain_pddl(), spec.problem_pddl(), spec.options_json());
}

void ToProto(const TaskInfo& in, v1::TaskInfo* out) {
  out->set_problem_name(in.problem_name);
  ToProto(in.vocabulary, out->mutable_vocabulary());
  ToProtoList(in.objects, out->mutable_objects());
  ToProtoList(in.atoms, out->mutable_atoms());
  ToProtoList(in.actions, out->mutable_actions());
  for (const GoalLiteral& g : in.goal) {
    v1::GoalLiteral* p = out->add_goal();
    p->set_atom(g.atom);
    p->set_positive(g.positive);
  }
  ToProto(in.initial.view(), out->mutable_initial());
  out->mutable_static_atoms()->Add(in.static_atoms.begin(), in.static_atoms.end());
  for (const std::vector<AtomId>& g : in.mutex_groups) {
    out->add_mutex_groups()->mutable_atoms()->Add(g.begin(), g.end());
  }
}

absl::StatusOr<TaskInfo> FromProto(const v1::TaskInfo& in) {
  TaskInfo out;
  out.problem_name = in.problem_name();
  out.vocabulary = FromProto(in.vocabulary());
  out.objects = ObjectsFromProto(in.objects());
  out.atoms = AtomsFromProto(in.atoms());
  out.actions = ActionsFromProto(in.actions());
  for (const v1::GoalLiteral& g : in.goal()) {
    if (g.atom() >= out.atoms.size()) {
      return absl::InvalidArgumentError(absl::StrCat("goal atom id ", g.atom(), " is outside the ",
                                                     out.atoms.size(), " atoms of the task"));
    }
    out.goal.push_back(GoalLiteral{g.atom(), g.positive()});
  }
  SYM_ASSIGN_OR_RETURN(out.initial, FromProto(in.initial(), out.words_per_state()));
  SYM_RETURN_IF_ERROR(CheckState(out.initial.view(), BoundsOf(out), "the initial state"));
  for (uint32_t a : in.static_atoms()) {
    if (a >= out.atoms.size() || (!out.static_atoms.empty() && a <= out.static_atoms.back())) {
      return absl::InvalidArgumentError(
          absl::StrCat("static atom id ", a, " is outside the ", out.atoms.size(),
                       " atoms of the task or not above the one before it (they are ascending)"));
    }
    out.static_atoms.push_back(a);
  }
  std::vector<char> grouped(out.atoms.size(), 0);
  for (const v1::AtomGroup& g : in.mutex_groups()) {
    std::vector<AtomId>& group = out.mutex_groups.emplace_back();
    for (uint32_t a : g.atoms()) {
      if (a >= out.atoms.size() || grouped[a]) {
        return absl::InvalidArgumentError(
            absl::StrCat("mutex group atom id ", a, " is outside the ", out.atoms.size(),
                         " atoms of the task or in a group already (groups are disjoint)"));
      }
      grouped[a] = 1;
      group.push_back(a);
    }
  }
  out.BuildIndex();
  return out;
}

void ToProto(const ExpandResult& in, v1::ExpandResponse* out) {
  out->Clear();
  AppendToProto(in, out);
}

namespace {

// Protobuf's varint coding, which `flips` uses inside its bytes.
void AppendVarint(uint64_t v, std::string& out) {
  uint8_t buffer[10];
  const uint8_t* end = google::protobuf::io::CodedOutputStream::WriteVarint64ToArray(v, buffer);
  out.append(reinterpret_cast<const char*>(buffer), static_cast<size_t>(end - buffer));
}

// A varint below `limit`; false when it is cut off, malformed or too large.
bool ReadVarint(google::protobuf::io::CodedInputStream& in, uint64_t limit, uint64_t& v) {
  return in.ReadVarint64(&v) && v < limit;
}

// Each successor of `in` as the atoms it flips against its parent (ExpandResponse.flips).
void AppendFlips(const ExpandResult& in, absl::Span<const StateView> parents, std::string& out) {
  const size_t w = in.words_per_state;
  for (size_t i = 0; i + 1 < in.begin.size(); ++i) {
    const uint64_t* parent = parents[i].bits.data();
    for (uint32_t j = in.begin[i]; j < in.begin[i + 1]; ++j) {
      const uint64_t* child = in.bits.data() + size_t{j} * w;
      size_t count = 0;
      for (size_t k = 0; k < w; ++k)
        count += static_cast<size_t>(std::popcount(child[k] ^ parent[k]));
      AppendVarint(count, out);
      int64_t previous = -1;
      for (size_t k = 0; k < w; ++k) {
        for (uint64_t d = child[k] ^ parent[k]; d != 0; d &= d - 1) {
          const int64_t id = static_cast<int64_t>(k * 64) + std::countr_zero(d);
          AppendVarint(static_cast<uint64_t>(id - previous - 1), out);
          previous = id;
        }
      }
    }
  }
}

// `count` successors of `parent` rebuilt from `flips`, which may flip only the first
// `num_atoms` atoms.
absl::Status ReadFlips(google::protobuf::io::CodedInputStream& flips,
                       absl::Span<const uint64_t> parent, size_t count, size_t num_atoms,
                       std::vector<uint64_t>& bits) {
  const uint64_t atoms = num_atoms;
  for (size_t j = 0; j < count; ++j) {
    const size_t at = bits.size();
    bits.insert(bits.end(), parent.begin(), parent.end());
    uint64_t n = 0;
    if (!ReadVarint(flips, atoms + 1, n)) {
      return absl::InvalidArgumentError("expand reply's flips are cut off or count too many atoms");
    }
    uint64_t id = ~uint64_t{0};  // one before the first
    for (uint64_t k = 0; k < n; ++k) {
      uint64_t gap = 0;
      if (!ReadVarint(flips, atoms, gap) || (id = id + 1 + gap) >= atoms) {
        return absl::InvalidArgumentError(
            absl::StrCat("expand reply's flips are cut off or name an atom beyond the task's ",
                         num_atoms, " atoms"));
      }
      bits[at + id / 64] ^= uint64_t{1} << (id % 64);
    }
  }
  return absl::OkStatus();
}

}  // namespace

void AppendToProto(const ExpandResult& in, v1::ExpandResponse* out,
                   absl::Span<const StateView> parents) {
  out->set_words_per_state(static_cast<uint32_t>(in.words_per_state));
  const uint32_t shift = static_cast<uint32_t>(out->action_size());
  if (out->begin_size() == 0) out->add_begin(0);
  for (size_t i = 1; i < in.begin.size(); ++i) out->add_begin(shift + in.begin[i]);
  out->mutable_action()->Add(in.action.begin(), in.action.end());
  if (parents.empty()) {
    AppendBits(in.bits, out->mutable_bits());
  } else {
    AppendFlips(in, parents, *out->mutable_flips());
  }
  // All successors have a snapshot or none does.
  if (!in.snapshots.empty()) {
    while (out->snapshots_size() < static_cast<int>(shift)) out->add_snapshots();
    for (const std::string& s : in.snapshots) out->add_snapshots(s);
  } else if (out->snapshots_size() != 0) {
    while (out->snapshots_size() < out->action_size()) out->add_snapshots();
  }
}

absl::Status CheckState(StateView state, const TaskBounds& task, absl::string_view what) {
  if (state.bits.size() != task.words_per_state()) {
    return absl::InvalidArgumentError(absl::StrCat(what, " has ", state.bits.size(),
                                                   " words; the task's states have ",
                                                   task.words_per_state()));
  }
  if (!PaddingClear(state.bits, task.num_atoms)) {
    return absl::InvalidArgumentError(absl::StrCat(
        what, " sets bits beyond the task's ", task.num_atoms, " atoms (the last word's padding)"));
  }
  return absl::OkStatus();
}

absl::Status FromProto(const v1::ExpandResponse& in, size_t num_parents, const TaskBounds& task,
                       ExpandResult& out) {
  out.Clear(task.words_per_state());
  return AppendFromProto(in, num_parents, task, out);
}

absl::Status AppendFromProto(const v1::ExpandResponse& in, size_t num_parents,
                             const TaskBounds& task, ExpandResult& out,
                             absl::Span<const StateView> parents) {
  const size_t words_per_state = task.words_per_state();
  const size_t num_actions = task.num_actions;
  if (in.words_per_state() != words_per_state || out.words_per_state != words_per_state) {
    return absl::InvalidArgumentError(absl::StrCat("expand reply has ", in.words_per_state(),
                                                   " words per state, expected ", words_per_state));
  }
  if (static_cast<size_t>(in.begin_size()) != num_parents + 1 || in.begin(0) != 0) {
    return absl::InvalidArgumentError(absl::StrCat("expand reply has ", in.begin_size(),
                                                   " offsets for ", num_parents, " parents"));
  }
  const size_t n = static_cast<size_t>(in.action_size());
  for (int i = 1; i < in.begin_size(); ++i) {
    if (in.begin(i) < in.begin(i - 1) || in.begin(i) > n) {
      return absl::InvalidArgumentError("expand reply has non-monotone successor offsets");
    }
  }
  if (in.begin(in.begin_size() - 1) != n) {
    return absl::InvalidArgumentError("expand reply's offsets do not cover its successors");
  }
  for (uint32_t a : in.action()) {
    if (a >= num_actions) {
      return absl::InvalidArgumentError(
          absl::StrCat("expand reply names action id ", a, " of ", num_actions));
    }
  }
  if (in.snapshots_size() != 0 && static_cast<size_t>(in.snapshots_size()) != n) {
    return absl::InvalidArgumentError(absl::StrCat("expand reply has ", in.snapshots_size(),
                                                   " snapshots for ", n, " successors"));
  }
  size_t snapshot_bytes = 0;
  for (const std::string& snapshot : in.snapshots()) snapshot_bytes += snapshot.size();
  SYM_RETURN_IF_ERROR(out.Reserve(n, snapshot_bytes));
  const size_t before = out.action.size();
  if (!in.flips().empty() || (n > 0 && in.bits().empty() && !parents.empty())) {
    if (parents.size() != num_parents) {
      return absl::InvalidArgumentError("expand reply sends flips, but its parents are not known");
    }
    if (!in.bits().empty()) {
      return absl::InvalidArgumentError("expand reply sends both bits and flips");
    }
    google::protobuf::io::CodedInputStream flips(
        reinterpret_cast<const uint8_t*>(in.flips().data()), static_cast<int>(in.flips().size()));
    for (size_t i = 0; i < num_parents; ++i) {
      if (parents[i].bits.size() != words_per_state) {
        return absl::InvalidArgumentError("expand: a parent has the wrong number of words");
      }
      SYM_RETURN_IF_ERROR(ReadFlips(flips, parents[i].bits, in.begin(i + 1) - in.begin(i),
                                    task.num_atoms, out.bits));
    }
    if (!flips.ExpectAtEnd()) {
      return absl::InvalidArgumentError("expand reply has flips beyond its successors");
    }
  } else {
    SYM_RETURN_IF_ERROR(ReadBits(in.bits(), n * words_per_state, "expand reply", &out.bits));
    for (size_t j = before; j < before + n; ++j) {
      const absl::Span<const uint64_t> successor(out.bits.data() + j * words_per_state,
                                                 words_per_state);
      if (!PaddingClear(successor, task.num_atoms)) {  // the message only when it fails
        return CheckState(StateView{successor, ""}, task,
                          absl::StrCat("expand reply's successor ", j - before));
      }
    }
  }
  const uint32_t shift = static_cast<uint32_t>(before);
  for (int i = 1; i < in.begin_size(); ++i) out.begin.push_back(shift + in.begin(i));
  out.action.insert(out.action.end(), in.action().begin(), in.action().end());
  // Snapshots: all successors have one or none do (the merged batch keeps that invariant).
  if (in.snapshots_size() != 0) {
    out.snapshots.resize(before);
    out.snapshots.insert(out.snapshots.end(), in.snapshots().begin(), in.snapshots().end());
    out.CountSnapshotBytes(snapshot_bytes);
  } else if (!out.snapshots.empty()) {
    out.snapshots.resize(out.action.size());
  }
  return absl::OkStatus();
}

void ToProto(const Budget& in, v1::Budget* out) {
  out->set_max_expansions(in.max_expansions);
  out->set_max_generated(in.max_generated);
  out->set_max_successor_calls(in.max_successor_calls);
  out->set_max_memory_bytes(in.max_memory_bytes);
  out->set_max_seconds(
      in.max_time == absl::InfiniteDuration() ? 0 : absl::ToDoubleSeconds(in.max_time));
}

Budget FromProto(const v1::Budget& in) {
  Budget out;
  out.max_expansions = in.max_expansions();
  out.max_generated = in.max_generated();
  out.max_successor_calls = in.max_successor_calls();
  out.max_memory_bytes = in.max_memory_bytes();
  out.max_time = in.max_seconds() > 0 ? absl::Seconds(in.max_seconds()) : absl::InfiniteDuration();
  return out;
}

void ToProto(const SearchStats& in, v1::SearchStats* out) {
  out->set_expanded(in.expanded);
  out->set_generated(in.generated);
  out->set_duplicates(in.duplicates);
  out->set_pruned_by_novelty(in.pruned_by_novelty);
  out->set_successor_calls(in.successor_calls);
  out->set_stored_states(in.stored_states);
  out->set_peak_memory_bytes(in.peak_memory_bytes);
  out->set_search_seconds(in.search_seconds);
}

SearchStats FromProto(const v1::SearchStats& in) {
  SearchStats out;
  out.expanded = in.expanded();
  out.generated = in.generated();
  out.duplicates = in.duplicates();
  out.pruned_by_novelty = in.pruned_by_novelty();
  out.successor_calls = in.successor_calls();
  out.stored_states = in.stored_states();
  out.peak_memory_bytes = in.peak_memory_bytes();
  out.search_seconds = in.search_seconds();
  return out;
}

v1::Outcome ToProto(SearchOutcome in) {
  switch (in) {
    case SearchOutcome::kSolved:
      return v1::OUTCOME_SOLVED;
    case SearchOutcome::kUnsolvable:
      return v1::OUTCOME_UNSOLVABLE;
    case SearchOutcome::kBudgetExhausted:
      return v1::OUTCOME_BUDGET_EXHAUSTED;
    case SearchOutcome::kTimeLimit:
      return v1::OUTCOME_TIME_LIMIT;
    case SearchOutcome::kCancelled:
      return v1::OUTCOME_CANCELLED;
    case SearchOutcome::kIncomplete:
      return v1::OUTCOME_INCOMPLETE;
  }
  return v1::OUTCOME_UNSPECIFIED;
}

absl::StatusOr<SearchOutcome> FromProto(v1::Outcome in) {
  switch (in) {
    case v1::OUTCOME_SOLVED:
      return SearchOutcome::kSolved;
    case v1::OUTCOME_UNSOLVABLE:
      return SearchOutcome::kUnsolvable;
    case v1::OUTCOME_BUDGET_EXHAUSTED:
      return SearchOutcome::kBudgetExhausted;
    case v1::OUTCOME_TIME_LIMIT:
      return SearchOutcome::kTimeLimit;
    case v1::OUTCOME_CANCELLED:
      return SearchOutcome::kCancelled;
    case v1::OUTCOME_INCOMPLETE:
      return SearchOutcome::kIncomplete;
    default:
      break;
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown outcome ", static_cast<int>(in)));
}

std::string OutcomeName(v1::Outcome in) {
  std::string name = v1::Outcome_Name(in);
  constexpr absl::string_view kPrefix = "OUTCOME_";
  if (absl::string_view(name).substr(0, kPrefix.size()) == kPrefix) name.erase(0, kPrefix.size());
  return name.empty() ? "UNSPECIFIED" : name;
}

void ToProto(const SearchProgress& in, v1::PlanProgress* out) {
  out->set_expanded(in.expanded);
  out->set_generated(in.generated);
  out->set_best_goal_count(in.best_goal_count);
  out->set_elapsed_seconds(in.elapsed_seconds);
  out->set_plans_found(in.plans_found);
  out->set_best_plan_length(in.best_plan_length);
  if (!in.new_plan.empty()) ToProtoList(in.new_plan, out->mutable_new_plan()->mutable_actions());
}
SearchProgress FromProto(const v1::PlanProgress& in) {
  SearchProgress out;
  out.expanded = in.expanded();
  out.generated = in.generated();
  out.best_goal_count = in.best_goal_count();
  out.elapsed_seconds = in.elapsed_seconds();
  out.plans_found = in.plans_found();
  out.best_plan_length = in.best_plan_length();
  out.new_plan = ActionsFromProto(in.new_plan().actions());
  return out;
}

void ToProto(const GroundingUsage& in, v1::GroundingUsage* out) {
  out->set_vlm_calls(in.vlm_calls);
  out->set_cache_hits(in.cache_hits);
  out->set_prompt_tokens(in.prompt_tokens);
  out->set_completion_tokens(in.completion_tokens);
}
GroundingUsage FromProto(const v1::GroundingUsage& in) {
  return GroundingUsage{in.vlm_calls(), in.cache_hits(), in.prompt_tokens(),
                        in.completion_tokens()};
}

void ToProto(const GrounderDescription& in, v1::DescribeGrounderResponse* out) {
  out->set_backend(in.backend);
  out->set_provider(in.provider);
  out->set_model(in.model);
  out->set_base_url(in.base_url);
  out->set_drop_atom_rate(in.noise.drop_atom_rate);
  out->set_spurious_atom_rate(in.noise.spurious_atom_rate);
  out->set_noise_seed(in.noise.seed);
}
GrounderDescription FromProto(const v1::DescribeGrounderResponse& in) {
  return GrounderDescription{
      in.backend(), in.provider(), in.model(), in.base_url(),
      NoiseConfig{in.drop_atom_rate(), in.spurious_atom_rate(), in.noise_seed()}};
}

void ToProto(const PlanRequest& in, const Budget& budget, v1::PlanRequest* out) {
  out->set_world(in.world);
  out->set_world_options_json(in.world_options_json);
  out->set_domain_pddl(in.domain_pddl);
  if (in.observation) {
    ToProto(*in.observation, out->mutable_observation());
  } else if (!in.objects.empty() || !in.init.empty()) {
    ToProtoList(in.objects, out->mutable_symbolic()->mutable_objects());
    ToProtoList(in.init, out->mutable_symbolic()->mutable_atoms());
  } else {
    out->set_problem_pddl(in.problem_pddl);
  }
  out->mutable_ground_observation()->set_value(in.ground_observation);
  if (!in.goal.empty()) {
    ToProtoList(in.goal, out->mutable_goal_atoms()->mutable_literals());
  } else if (!in.goal_text.empty()) {
    out->set_goal_text(in.goal_text);
  }
  out->set_engine(in.engine);
  for (const auto& [key, value] : in.engine_options) (*out->mutable_engine_options())[key] = value;
  ToProto(budget, out->mutable_budget());
  out->set_include_trajectory(in.include_trajectory);
}

absl::StatusOr<PlanRequest> FromProto(const v1::PlanRequest& in) {
  const size_t spec_bytes =
      in.domain_pddl().size() + in.problem_pddl().size() + in.world_options_json().size();
  if (spec_bytes > kMaxSpecBytes) {
    return absl::ResourceExhaustedError(absl::StrCat("the request's PDDL and options of ",
                                                     spec_bytes, " bytes exceed the limit of ",
                                                     kMaxSpecBytes));
  }
  PlanRequest out;
  out.world = in.world().empty() ? "pddl" : in.world();
  out.world_options_json = in.world_options_json();
  out.domain_pddl = in.domain_pddl();
  switch (in.start_case()) {
    case v1::PlanRequest::kProblemPddl:
      out.problem_pddl = in.problem_pddl();
      break;
    case v1::PlanRequest::kObservation:
      SYM_RETURN_IF_ERROR(CheckObservationSize(in.observation()));
      out.observation = FromProto(in.observation());
      break;
    case v1::PlanRequest::kSymbolic:
      out.objects = ObjectsFromProto(in.symbolic().objects());
      out.init = AtomsFromProto(in.symbolic().atoms());
      break;
    default:
      return absl::InvalidArgumentError(
          "plan request has no start: set problem_pddl, observation or symbolic");
  }
  out.ground_observation = in.has_ground_observation() ? in.ground_observation().value() : true;
  if (in.goal_case() == v1::PlanRequest::kGoalAtoms) {
    out.goal = AtomsFromProto(in.goal_atoms().literals());
  } else if (in.goal_case() == v1::PlanRequest::kGoalText) {
    out.goal_text = in.goal_text();
  }
  out.engine = in.engine().empty() ? std::string(kDefaultEngine) : in.engine();
  out.engine_options = EngineOptions(in.engine_options().begin(), in.engine_options().end());
  out.include_trajectory = in.include_trajectory();
  return out;
}

void ToProto(const PlanResult& in, v1::PlanResponse* out) {
  out->set_outcome(ToProto(in.outcome));
  ToProtoList(in.plan, out->mutable_plan()->mutable_actions());
  ToProto(in.stats, out->mutable_stats());
  v1::GroundedProblem* problem = out->mutable_problem();
  ToProtoList(in.objects, problem->mutable_objects());
  ToProtoList(in.init, problem->mutable_init());
  ToProtoList(in.goal, problem->mutable_goal());
  problem->set_problem_pddl(in.problem_pddl);
  out->set_validated(in.validated);
  ToProto(in.grounding, out->mutable_grounding());
  out->set_total_seconds(in.total_seconds);
  for (const std::string& w : in.warnings) out->add_warnings(w);
  out->set_proven_optimal(in.proven_optimal);
  for (const PlanImprovement& p : in.improvements) {
    v1::PlanImprovement* o = out->add_improvements();
    o->set_length(p.length);
    o->set_expanded(p.expanded);
    o->set_seconds(p.seconds);
  }
  for (const std::vector<Atom>& state : in.trajectory) {
    ToProtoList(state, out->add_trajectory()->mutable_atoms());
  }
}

absl::StatusOr<PlanResult> FromProto(const v1::PlanResponse& in) {
  PlanResult out;
  SYM_ASSIGN_OR_RETURN(out.outcome, FromProto(in.outcome()));
  out.plan = ActionsFromProto(in.plan().actions());
  out.stats = FromProto(in.stats());
  out.objects = ObjectsFromProto(in.problem().objects());
  out.init = AtomsFromProto(in.problem().init());
  out.goal = AtomsFromProto(in.problem().goal());
  out.problem_pddl = in.problem().problem_pddl();
  out.validated = in.validated();
  out.grounding = FromProto(in.grounding());
  out.total_seconds = in.total_seconds();
  out.warnings.assign(in.warnings().begin(), in.warnings().end());
  out.proven_optimal = in.proven_optimal();
  for (const v1::PlanImprovement& p : in.improvements()) {
    out.improvements.push_back({p.length(), p.expanded(), p.seconds()});
  }
  for (const v1::StateAtoms& state : in.trajectory()) {
    out.trajectory.push_back(AtomsFromProto(state.atoms()));
  }
  return out;
}

}  // namespace symbolizer::convert

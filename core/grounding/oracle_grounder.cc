#include "core/grounding/oracle_grounder.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "core/util/rng.h"
#include "core/util/status_macros.h"
#include "core/util/text.h"

namespace symbolizer {
namespace {

// FNV-1a, 64 bit: stable across processes and builds (absl::Hash is salted per process).
class StableHasher {
 public:
  void Bytes(absl::string_view bytes) {
    Word(bytes.size());  // length prefix: ("ab","c") and ("a","bc") differ
    for (unsigned char c : bytes) {
      h_ ^= c;
      h_ *= 0x100000001b3ULL;
    }
  }
  void Word(uint64_t w) {
    for (int i = 0; i < 8; ++i) {
      h_ ^= (w >> (8 * i)) & 0xff;
      h_ *= 0x100000001b3ULL;
    }
  }
  void AtomList(const std::vector<Atom>& atoms) {
    Word(atoms.size());
    for (const Atom& a : atoms) {
      Bytes(a.predicate);
      Word(a.args.size());
      for (const std::string& arg : a.args) Bytes(arg);
      Word(a.negated ? 1 : 0);
    }
  }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ULL;
};

uint64_t StreamSeed(uint64_t seed, uint64_t content_key, uint64_t stream) {
  StableHasher h;
  h.Word(seed);
  h.Word(content_key);
  h.Word(stream);
  return h.value();
}

absl::Status CheckTruth(const Observation& observation) {
  if (!observation.truth.has_value()) {
    return absl::FailedPreconditionError(
        "the oracle grounder needs an observation that carries ground truth (one rendered by a "
        "simulator); this observation has none, so use a VLM backend for it");
  }
  return absl::OkStatus();
}

absl::Status CheckDeadline(const Deadline& deadline) {
  if (deadline.Expired()) return absl::DeadlineExceededError("deadline passed before grounding");
  return absl::OkStatus();
}

// Well-typed candidates for one predicate: for each parameter, the objects of fitting type.
struct PredicateCandidates {
  const PredicateDef* predicate;
  std::vector<std::vector<const Object*>> args;
  double groundings;
};

}  // namespace

uint64_t ObservationContentKey(const Observation& observation) {
  StableHasher h;
  h.Bytes(observation.image);
  h.Bytes(observation.mime_type);
  h.Bytes(observation.text);
  h.Word(observation.truth.has_value() ? 1 : 0);
  if (observation.truth.has_value()) {
    h.Word(observation.truth->objects.size());
    for (const Object& o : observation.truth->objects) {
      h.Bytes(o.name);
      h.Bytes(o.type);
    }
    h.AtomList(observation.truth->atoms);
    h.AtomList(observation.truth->goal);
  }
  return h.value();
}

std::vector<Atom> ApplyAtomNoise(const NoiseConfig& noise, uint64_t content_key,
                                 const Vocabulary& vocabulary, const std::vector<Object>& objects,
                                 const std::vector<Atom>& true_atoms) {
  std::vector<Atom> out;
  out.reserve(true_atoms.size());
  // Separate streams: changing one rate never changes which atoms the other one picks.
  SplitMix64 drop_rng(StreamSeed(noise.seed, content_key, 1));
  for (const Atom& a : true_atoms) {
    if (drop_rng.Uniform() < noise.drop_atom_rate) continue;
    out.push_back(a);
  }

  SplitMix64 add_rng(StreamSeed(noise.seed, content_key, 2));
  const double expected = noise.spurious_atom_rate * static_cast<double>(true_atoms.size());
  size_t wanted = static_cast<size_t>(std::floor(expected));
  if (add_rng.Uniform() < expected - std::floor(expected)) ++wanted;
  if (wanted == 0) return out;

  // Every well-typed atom is equally likely: predicates are weighted by their groundings.
  std::vector<Object> pool = objects;
  for (const Object& c : vocabulary.constants) {
    if (std::none_of(pool.begin(), pool.end(), [&](const Object& o) { return o.name == c.name; })) {
      pool.push_back(c);
    }
  }
  std::vector<PredicateCandidates> candidates;
  double total = 0;
  for (const PredicateDef& p : vocabulary.predicates) {
    PredicateCandidates c{&p, {}, 1.0};
    for (const Parameter& param : p.params) {
      std::vector<const Object*> fitting;
      for (const Object& o : pool) {
        if (vocabulary.IsSubtype(o.type, param.type)) fitting.push_back(&o);
      }
      c.groundings *= static_cast<double>(fitting.size());
      c.args.push_back(std::move(fitting));
    }
    if (c.groundings == 0) continue;
    total += c.groundings;
    candidates.push_back(std::move(c));
  }
  if (candidates.empty()) return out;

  absl::flat_hash_set<Atom> taken(true_atoms.begin(), true_atoms.end());
  // Bounded attempts: a nearly full atom space must not make this loop forever.
  const size_t max_attempts = 64 * wanted + 256;
  size_t added = 0;
  for (size_t attempt = 0; attempt < max_attempts && added < wanted; ++attempt) {
    double r = add_rng.Uniform() * total;
    const PredicateCandidates* pick = &candidates.back();
    for (const PredicateCandidates& c : candidates) {
      if (r < c.groundings) {
        pick = &c;
        break;
      }
      r -= c.groundings;
    }
    Atom atom;
    atom.predicate = pick->predicate->name;
    for (const std::vector<const Object*>& fitting : pick->args) {
      // Scaled, not Below (modulo): the noise streams stay what they were.
      const double scaled = add_rng.Uniform() * static_cast<double>(fitting.size());
      atom.args.push_back(fitting[static_cast<size_t>(scaled) % fitting.size()]->name);
    }
    if (!taken.insert(atom).second) continue;
    out.push_back(std::move(atom));
    ++added;
  }
  return out;
}

uint64_t OracleGrounder::LookKey(const Observation& observation) {
  const uint64_t content = ObservationContentKey(observation);
  if (!noise_.fresh_looks) return content;
  absl::MutexLock lock(&mu_);
  if (looks_.size() > (1u << 16)) looks_.clear();
  const uint64_t look = looks_[content]++;
  // The first look is the content's own draw: what the non-fresh grounder would read.
  return look == 0 ? content : StreamSeed(content, look, 3);
}

absl::Status OracleGrounder::Validate(const NoiseConfig& noise) {
  if (!std::isfinite(noise.drop_atom_rate) || noise.drop_atom_rate < 0 ||
      noise.drop_atom_rate > 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("drop_atom_rate must be in [0, 1], got ", noise.drop_atom_rate));
  }
  if (!std::isfinite(noise.spurious_atom_rate) || noise.spurious_atom_rate < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("spurious_atom_rate must be >= 0, got ", noise.spurious_atom_rate));
  }
  return absl::OkStatus();
}

absl::StatusOr<GroundedState> OracleGrounder::GroundObjects(const Vocabulary& vocabulary,
                                                            const Observation& observation,
                                                            const CallContext& call) {
  SYM_RETURN_IF_ERROR(CheckDeadline(call.deadline));
  SYM_RETURN_IF_ERROR(CheckTruth(observation));
  GroundedState state;
  std::set<std::string> seen;
  for (const Object& o : observation.truth->objects) {
    if (!vocabulary.HasType(o.type)) {
      return absl::InvalidArgumentError(absl::StrCat("ground-truth object '", o.name,
                                                     "' has type '", o.type,
                                                     "', which the domain does not declare"));
    }
    if (!seen.insert(o.name).second) continue;
    state.objects.push_back(o);
  }
  return state;
}

absl::StatusOr<GroundedState> OracleGrounder::GroundAtoms(const Vocabulary& vocabulary,
                                                          const Observation& observation,
                                                          const std::vector<Object>& objects,
                                                          const CallContext& call) {
  SYM_RETURN_IF_ERROR(CheckDeadline(call.deadline));
  SYM_RETURN_IF_ERROR(CheckTruth(observation));
  SYM_RETURN_IF_ERROR(Validate(noise_));
  GroundedState state;
  state.objects = objects;
  std::vector<Atom> truth;
  absl::flat_hash_set<Atom> seen;
  for (const Atom& a : observation.truth->atoms) {
    if (a.negated) continue;
    if (absl::Status ok = vocabulary.CheckAtom(a, objects); !ok.ok()) {
      state.diagnostics.push_back(absl::StrCat("dropped ", a.ToString(), ": ", ok.message()));
      continue;
    }
    if (seen.insert(a).second) truth.push_back(a);
  }
  std::vector<Atom> atoms = truth;
  if (noise_.drop_atom_rate > 0 || noise_.spurious_atom_rate > 0) {
    atoms = ApplyAtomNoise(noise_, LookKey(observation), vocabulary, objects, truth);
  }
  // The same re-check every backend's reply gets.
  for (Atom& a : atoms) {
    if (vocabulary.CheckAtom(a, objects).ok()) state.atoms.push_back(std::move(a));
  }
  return state;
}

absl::StatusOr<GroundedGoal> OracleGrounder::GroundGoal(const Vocabulary& vocabulary,
                                                        const std::vector<Object>& objects,
                                                        const std::string& goal_text,
                                                        const Observation& observation,
                                                        const CallContext& call) {
  SYM_RETURN_IF_ERROR(CheckDeadline(call.deadline));
  if (!observation.truth.has_value() || observation.truth->goal.empty()) {
    return absl::FailedPreconditionError(
        "the oracle grounder grounds a goal only from an observation whose ground truth "
        "carries the scene's goal; this observation has none");
  }
  // The oracle reads no language: it knows the meaning of the one instruction that came with the
  // ground truth, and nothing else. Any other text would be silently replaced by the scene's
  // own goal.
  const std::string known(
      absl::StripAsciiWhitespace(CollapseWhitespace(observation.truth->goal_text)));
  const std::string asked(absl::StripAsciiWhitespace(CollapseWhitespace(goal_text)));
  if (!asked.empty() && asked != known) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the oracle grounder cannot ground goal text (\"", goal_text,
        "\"): it knows only the scene's own goal. Ground goal text with the vlm backend, or give "
        "the goal as atoms, or leave the goal out to plan the problem's own goal"));
  }
  GroundedGoal goal;
  for (const Atom& literal : observation.truth->goal) {
    absl::Status ok = vocabulary.CheckAtom(literal.Positive(), objects);
    if (!ok.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("ground-truth goal literal does not fit the objects: ", ok.message()));
    }
    goal.literals.push_back(literal);
  }
  return goal;
}

absl::StatusOr<GroundedState> OracleGrounder::PredictSuccessor(const Vocabulary&,
                                                               const std::vector<Object>&,
                                                               const std::vector<Atom>&,
                                                               const GroundAction&,
                                                               const CallContext&) {
  return absl::UnimplementedError(
      "the oracle grounder cannot predict successors: it has no action model (ask the "
      "simulator's Step instead)");
}

}  // namespace symbolizer

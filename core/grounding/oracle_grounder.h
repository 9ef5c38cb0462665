// The offline `oracle` grounding backend: it returns the ground truth a simulator attached to
// its observation (objects, the atoms that hold, the scene's goal), through the same Grounder
// interface the VLM backends implement. With a NoiseConfig it becomes the `noisy` backend:
// seeded rates of dropped true atoms and spurious (well-typed, false) atoms, for robustness
// studies. Noise is a pure function of (seed, observation content), so reruns are identical.
#ifndef SYMBOLIZER_CORE_GROUNDING_ORACLE_GROUNDER_H_
#define SYMBOLIZER_CORE_GROUNDING_ORACLE_GROUNDER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"

namespace symbolizer {

class OracleGrounder : public Grounder {
 public:
  // Exact ground truth.
  OracleGrounder() = default;
  // Ground truth with seeded noise on the atoms (GroundAtoms / GroundState only; objects and
  // goals are exact). INVALID_ARGUMENT from Validate() for rates outside their ranges.
  explicit OracleGrounder(const NoiseConfig& noise) : noise_(noise) {}

  // OK when the rates are usable: drop in [0, 1], spurious >= 0 (both finite).
  static absl::Status Validate(const NoiseConfig& noise);

  // FAILED_PRECONDITION when the observation carries no ground truth; INVALID_ARGUMENT when an
  // object's type is not in the vocabulary.
  absl::StatusOr<GroundedState> GroundObjects(const Vocabulary& vocabulary,
                                              const Observation& observation,
                                              const CallContext& call) override;
  // The true atoms that are well-typed over `objects` (others are left out), then the noise.
  absl::StatusOr<GroundedState> GroundAtoms(const Vocabulary& vocabulary,
                                            const Observation& observation,
                                            const std::vector<Object>& objects,
                                            const CallContext& call) override;
  // The observation's ground-truth goal (goal_text is not read: the oracle knows the answer).
  // FAILED_PRECONDITION when the observation carries no goal.
  absl::StatusOr<GroundedGoal> GroundGoal(const Vocabulary& vocabulary,
                                          const std::vector<Object>& objects,
                                          const std::string& goal_text,
                                          const Observation& observation,
                                          const CallContext& call) override;
  // UNIMPLEMENTED: the oracle has no action model to predict with.
  absl::StatusOr<GroundedState> PredictSuccessor(const Vocabulary& vocabulary,
                                                 const std::vector<Object>& objects,
                                                 const std::vector<Atom>& atoms,
                                                 const GroundAction& action,
                                                 const CallContext& call) override;

  const NoiseConfig& noise() const { return noise_; }

 private:
  // The noise's content key of the next look at `observation` (NoiseConfig::fresh_looks).
  uint64_t LookKey(const Observation& observation);

  NoiseConfig noise_;
  absl::Mutex mu_;
  // Looks so far per observation content (fresh_looks); cleared when it grows past a bound.
  absl::flat_hash_map<uint64_t, uint64_t> looks_ ABSL_GUARDED_BY(mu_);
};

// Applies `noise` to `true_atoms` (assumed well-typed over `objects`): each true atom is dropped
// with probability drop_atom_rate; about spurious_atom_rate * |true_atoms| distinct false atoms
// (never one of `true_atoms`) are added, with arguments drawn from the objects of fitting type.
// Deterministic for (noise.seed, content_key, inputs). Exposed for tests and the evaluation.
std::vector<Atom> ApplyAtomNoise(const NoiseConfig& noise, uint64_t content_key,
                                 const Vocabulary& vocabulary, const std::vector<Object>& objects,
                                 const std::vector<Atom>& true_atoms);

// A stable (process-independent) 64-bit hash of an observation's content: image bytes, MIME
// type, text and ground truth. Seeds the noise.
uint64_t ObservationContentKey(const Observation& observation);

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_GROUNDING_ORACLE_GROUNDER_H_

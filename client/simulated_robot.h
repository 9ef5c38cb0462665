// A simulated robot for closed-loop execution: the true world is a task of its
// own in a simulator (never the planner's), stepped by action name, and a
// disturbance model acts after each action: a slip (the action has no effect,
// or the effect of another applicable action), a knock (a block on top of a
// tower falls to the table; in the physics worlds the new scene is laid out and
// settled by Bullet) and observation noise (one atom of the ground truth the
// observation carries is dropped or a false one added, so the oracle grounder
// re-grounds a wrong atom). The observation is the true state's rendered image
// (or text).
#ifndef SYMBOLIZER_CLIENT_SIMULATED_ROBOT_H_
#define SYMBOLIZER_CLIENT_SIMULATED_ROBOT_H_

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/successor/simulator_port.h"

namespace symbolizer::client {

// Probabilities per step.
struct Disturbances {
  double slip = 0;
  double knock = 0;
  double noise = 0;
  bool any() const { return slip > 0 || knock > 0 || noise > 0; }
};

// "slip=0.1,knock=0.05,noise=0.02" (any subset; "" is none). INVALID_ARGUMENT
// for an unknown name or a rate outside [0, 1].
absl::StatusOr<Disturbances> ParseDisturbances(absl::string_view spec);

class SimulatedRobot {
 public:
  // Compiles `spec` in `simulator` (borrowed) as the true world.
  static absl::StatusOr<std::unique_ptr<SimulatedRobot>> Create(SimulatorPort& simulator,
                                                                const TaskSpec& spec,
                                                                Disturbances disturbances,
                                                                uint64_t seed,
                                                                const Deadline& deadline);

  struct Executed {
    bool applied = false;     // the true world changed as the action says
    std::string disturbance;  // what the disturbance model did; empty for nothing
  };
  // Executes `action` in the true world, then lets the disturbance model act.
  // An action that is not applicable in the true state has no effect (applied =
  // false).
  absl::StatusOr<Executed> Execute(const GroundAction& action, const Deadline& deadline);
  // The true state's observation; `noise` (may be null) tells what the noise
  // model changed.
  absl::StatusOr<Observation> Observe(const Deadline& deadline, std::string* noise);

  bool GoalHolds() const { return info_.IsGoal(state_.view()); }
  const TaskSpec& spec() const { return spec_; }
  const State& state() const { return state_; }

 private:
  SimulatedRobot(SimulatorPort& simulator, Disturbances disturbances, uint64_t seed)
      : simulator_(simulator), disturbances_(disturbances), random_(seed) {}
  bool Chance(double p) { return p > 0 && std::uniform_real_distribution<>(0, 1)(random_) < p; }
  absl::Status Become(const TaskSpec& spec, const Deadline& deadline);
  absl::StatusOr<std::string> Slip(ActionId intended, const Deadline& deadline);
  absl::StatusOr<std::string> Knock(const Deadline& deadline);

  SimulatorPort& simulator_;
  Disturbances disturbances_;
  std::mt19937_64 random_;
  TaskSpec spec_;
  TaskInfo info_;
  State state_;
};

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_SIMULATED_ROBOT_H_

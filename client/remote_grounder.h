// RemoteGrounder: core's Grounder interface over the GroundingService, so the planner pipeline
// grounds through a grounding server exactly as it would in-process.
#ifndef SYMBOLIZER_CLIENT_REMOTE_GROUNDER_H_
#define SYMBOLIZER_CLIENT_REMOTE_GROUNDER_H_

#include <memory>
#include <string>
#include <vector>

#include "client/grounding_client.h"
#include "core/grounding/grounder.h"

namespace symbolizer::client {

class RemoteGrounder : public Grounder {
 public:
  explicit RemoteGrounder(std::shared_ptr<grpc::Channel> channel) : client_(std::move(channel)) {}

  absl::StatusOr<GroundedState> GroundObjects(const Vocabulary& vocabulary,
                                              const Observation& observation,
                                              const CallContext& call) override {
    return client_.GroundObjects(vocabulary, observation, call);
  }
  absl::StatusOr<GroundedState> GroundAtoms(const Vocabulary& vocabulary,
                                            const Observation& observation,
                                            const std::vector<Object>& objects,
                                            const CallContext& call) override {
    return client_.GroundPredicates(vocabulary, observation, objects, call);
  }
  // One round trip for both stages.
  absl::StatusOr<GroundedState> GroundState(const Vocabulary& vocabulary,
                                            const Observation& observation,
                                            const CallContext& call) override {
    return client_.GroundState(vocabulary, observation, call);
  }
  absl::StatusOr<GroundedGoal> GroundGoal(const Vocabulary& vocabulary,
                                          const std::vector<Object>& objects,
                                          const std::string& goal_text,
                                          const Observation& observation,
                                          const CallContext& call) override {
    return client_.GroundGoal(vocabulary, objects, goal_text, observation, call);
  }
  absl::StatusOr<GroundedState> PredictSuccessor(const Vocabulary& vocabulary,
                                                 const std::vector<Object>& objects,
                                                 const std::vector<Atom>& atoms,
                                                 const GroundAction& action,
                                                 const CallContext& call) override {
    return client_.PredictSuccessor(vocabulary, objects, atoms, action, call);
  }
  // What the grounding service grounds with (its Describe RPC).
  absl::StatusOr<GrounderDescription> Describe(const CallContext& call) {
    return client_.Describe(call);
  }

 private:
  GroundingClient client_;
};

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_REMOTE_GROUNDER_H_

// GroundingClient: the GroundingService RPCs as typed calls returning StatusOr. RemoteGrounder
// (remote_grounder.h) wraps it as a core Grounder. Thread-safe.
#ifndef SYMBOLIZER_CLIENT_GROUNDING_CLIENT_H_
#define SYMBOLIZER_CLIENT_GROUNDING_CLIENT_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"
#include "symbolizer/v1/grounding.grpc.pb.h"

namespace symbolizer::client {

class GroundingClient {
 public:
  explicit GroundingClient(std::shared_ptr<grpc::Channel> channel);
  explicit GroundingClient(std::unique_ptr<v1::GroundingService::StubInterface> stub);

  absl::StatusOr<GroundedState> GroundObjects(const Vocabulary& vocabulary,
                                              const Observation& observation,
                                              const CallContext& call);
  absl::StatusOr<GroundedState> GroundPredicates(const Vocabulary& vocabulary,
                                                 const Observation& observation,
                                                 const std::vector<Object>& objects,
                                                 const CallContext& call);
  absl::StatusOr<GroundedState> GroundState(const Vocabulary& vocabulary,
                                            const Observation& observation,
                                            const CallContext& call);
  absl::StatusOr<GroundedGoal> GroundGoal(const Vocabulary& vocabulary,
                                          const std::vector<Object>& objects,
                                          const std::string& goal_text,
                                          const Observation& observation, const CallContext& call);
  absl::StatusOr<GroundedState> PredictSuccessor(const Vocabulary& vocabulary,
                                                 const std::vector<Object>& objects,
                                                 const std::vector<Atom>& atoms,
                                                 const GroundAction& action,
                                                 const CallContext& call);
  // What the service grounds with (its Describe).
  absl::StatusOr<GrounderDescription> Describe(const CallContext& call);

 private:
  std::unique_ptr<v1::GroundingService::StubInterface> stub_;
};

}  // namespace symbolizer::client

#endif  // SYMBOLIZER_CLIENT_GROUNDING_CLIENT_H_

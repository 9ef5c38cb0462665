#include "client/grounding_client.h"

#include "client/channel.h"
#include "core/util/status_macros.h"
#include "proto/convert/convert.h"

namespace symbolizer::client {

GroundingClient::GroundingClient(std::shared_ptr<grpc::Channel> channel)
    : stub_(v1::GroundingService::NewStub(std::move(channel))) {}

GroundingClient::GroundingClient(std::unique_ptr<v1::GroundingService::StubInterface> stub)
    : stub_(std::move(stub)) {}

absl::StatusOr<GroundedState> GroundingClient::GroundObjects(const Vocabulary& vocabulary,
                                                             const Observation& observation,
                                                             const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::GroundObjectsRequest request;
  convert::ToProto(vocabulary, request.mutable_vocabulary());
  convert::ToProto(observation, request.mutable_observation());
  v1::GroundObjectsResponse response;
  SYM_RETURN_IF_ERROR(
      FromGrpcStatus(stub_->GroundObjects(&context, request, &response), "GroundObjects"));
  GroundedState out;
  out.objects = convert::ObjectsFromProto(response.objects());
  out.usage = convert::FromProto(response.usage());
  return out;
}

absl::StatusOr<GroundedState> GroundingClient::GroundPredicates(const Vocabulary& vocabulary,
                                                                const Observation& observation,
                                                                const std::vector<Object>& objects,
                                                                const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::GroundPredicatesRequest request;
  convert::ToProto(vocabulary, request.mutable_vocabulary());
  convert::ToProto(observation, request.mutable_observation());
  convert::ToProtoList(objects, request.mutable_objects());
  v1::GroundPredicatesResponse response;
  SYM_RETURN_IF_ERROR(
      FromGrpcStatus(stub_->GroundPredicates(&context, request, &response), "GroundPredicates"));
  GroundedState out;
  out.objects = objects;
  out.atoms = convert::AtomsFromProto(response.atoms());
  out.usage = convert::FromProto(response.usage());
  return out;
}

absl::StatusOr<GroundedState> GroundingClient::GroundState(const Vocabulary& vocabulary,
                                                           const Observation& observation,
                                                           const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::GroundStateRequest request;
  convert::ToProto(vocabulary, request.mutable_vocabulary());
  convert::ToProto(observation, request.mutable_observation());
  v1::GroundStateResponse response;
  SYM_RETURN_IF_ERROR(
      FromGrpcStatus(stub_->GroundState(&context, request, &response), "GroundState"));
  GroundedState out;
  out.objects = convert::ObjectsFromProto(response.objects());
  out.atoms = convert::AtomsFromProto(response.atoms());
  out.usage = convert::FromProto(response.usage());
  return out;
}

absl::StatusOr<GroundedGoal> GroundingClient::GroundGoal(const Vocabulary& vocabulary,
                                                         const std::vector<Object>& objects,
                                                         const std::string& goal_text,
                                                         const Observation& observation,
                                                         const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::GroundGoalRequest request;
  convert::ToProto(vocabulary, request.mutable_vocabulary());
  convert::ToProtoList(objects, request.mutable_objects());
  request.set_goal_text(goal_text);
  convert::ToProto(observation, request.mutable_observation());
  v1::GroundGoalResponse response;
  SYM_RETURN_IF_ERROR(
      FromGrpcStatus(stub_->GroundGoal(&context, request, &response), "GroundGoal"));
  GroundedGoal out;
  out.literals = convert::AtomsFromProto(response.literals());
  out.usage = convert::FromProto(response.usage());
  return out;
}

absl::StatusOr<GroundedState> GroundingClient::PredictSuccessor(const Vocabulary& vocabulary,
                                                                const std::vector<Object>& objects,
                                                                const std::vector<Atom>& atoms,
                                                                const GroundAction& action,
                                                                const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::PredictSuccessorRequest request;
  convert::ToProto(vocabulary, request.mutable_vocabulary());
  convert::ToProtoList(objects, request.mutable_objects());
  convert::ToProtoList(atoms, request.mutable_atoms());
  convert::ToProto(action, request.mutable_action());
  v1::PredictSuccessorResponse response;
  SYM_RETURN_IF_ERROR(
      FromGrpcStatus(stub_->PredictSuccessor(&context, request, &response), "PredictSuccessor"));
  GroundedState out;
  out.objects = convert::ObjectsFromProto(response.objects());
  out.atoms = convert::AtomsFromProto(response.atoms());
  out.usage = convert::FromProto(response.usage());
  return out;
}

absl::StatusOr<GrounderDescription> GroundingClient::Describe(const CallContext& call) {
  grpc::ClientContext context;
  SetCallContext(context, call);
  v1::DescribeGrounderResponse response;
  SYM_RETURN_IF_ERROR(FromGrpcStatus(
      stub_->Describe(&context, v1::DescribeGrounderRequest(), &response), "Describe"));
  return convert::FromProto(response);
}

}  // namespace symbolizer::client

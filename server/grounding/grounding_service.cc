#include "server/grounding/grounding_service.h"

#include "proto/convert/convert.h"
#include "server/common/deadline.h"
#include "server/common/status.h"

namespace symbolizer::server {
namespace {

absl::Status CheckObservation(const v1::Observation& observation) {
  if (observation.image().empty() && observation.text().empty() && !observation.has_truth()) {
    return absl::InvalidArgumentError("observation is empty: give an image or a text");
  }
  if (!observation.image().empty() && observation.mime_type().empty()) {
    return absl::InvalidArgumentError("observation image has no MIME type");
  }
  return absl::OkStatus();
}

}  // namespace

grpc::Status GroundingServiceImpl::GroundObjects(grpc::ServerContext* context,
                                                 const v1::GroundObjectsRequest* request,
                                                 v1::GroundObjectsResponse* response) {
  if (absl::Status ok = CheckObservation(request->observation()); !ok.ok()) return ToGrpcStatus(ok);
  absl::StatusOr<GroundedState> state =
      grounder_.GroundObjects(convert::FromProto(request->vocabulary()),
                              convert::FromProto(request->observation()),
                              DeadlineFromContext(*context));
  if (!state.ok()) return ToGrpcStatus(state.status());
  convert::ToProtoList(state->objects, response->mutable_objects());
  convert::ToProto(state->usage, response->mutable_usage());
  return grpc::Status::OK;
}

grpc::Status GroundingServiceImpl::GroundPredicates(grpc::ServerContext* context,
                                                    const v1::GroundPredicatesRequest* request,
                                                    v1::GroundPredicatesResponse* response) {
  if (absl::Status ok = CheckObservation(request->observation()); !ok.ok()) return ToGrpcStatus(ok);
  absl::StatusOr<GroundedState> state = grounder_.GroundAtoms(
      convert::FromProto(request->vocabulary()), convert::FromProto(request->observation()),
      convert::ObjectsFromProto(request->objects()), DeadlineFromContext(*context));
  if (!state.ok()) return ToGrpcStatus(state.status());
  convert::ToProtoList(state->atoms, response->mutable_atoms());
  convert::ToProto(state->usage, response->mutable_usage());
  return grpc::Status::OK;
}

grpc::Status GroundingServiceImpl::GroundState(grpc::ServerContext* context,
                                               const v1::GroundStateRequest* request,
                                               v1::GroundStateResponse* response) {
  if (absl::Status ok = CheckObservation(request->observation()); !ok.ok()) return ToGrpcStatus(ok);
  absl::StatusOr<GroundedState> state =
      grounder_.GroundState(convert::FromProto(request->vocabulary()),
                            convert::FromProto(request->observation()),
                            DeadlineFromContext(*context));
  if (!state.ok()) return ToGrpcStatus(state.status());
  convert::ToProtoList(state->objects, response->mutable_objects());
  convert::ToProtoList(state->atoms, response->mutable_atoms());
  convert::ToProto(state->usage, response->mutable_usage());
  return grpc::Status::OK;
}

grpc::Status GroundingServiceImpl::GroundGoal(grpc::ServerContext* context,
                                              const v1::GroundGoalRequest* request,
                                              v1::GroundGoalResponse* response) {
  absl::StatusOr<GroundedGoal> goal = grounder_.GroundGoal(
      convert::FromProto(request->vocabulary()), convert::ObjectsFromProto(request->objects()),
      request->goal_text(), convert::FromProto(request->observation()),
      DeadlineFromContext(*context));
  if (!goal.ok()) return ToGrpcStatus(goal.status());
  convert::ToProtoList(goal->literals, response->mutable_literals());
  convert::ToProto(goal->usage, response->mutable_usage());
  return grpc::Status::OK;
}

grpc::Status GroundingServiceImpl::PredictSuccessor(grpc::ServerContext* context,
                                                    const v1::PredictSuccessorRequest* request,
                                                    v1::PredictSuccessorResponse* response) {
  if (request->action().name().empty()) {
    return ToGrpcStatus(absl::InvalidArgumentError("predict-successor request has no action"));
  }
  absl::StatusOr<GroundedState> state = grounder_.PredictSuccessor(
      convert::FromProto(request->vocabulary()), convert::ObjectsFromProto(request->objects()),
      convert::AtomsFromProto(request->atoms()), convert::FromProto(request->action()),
      DeadlineFromContext(*context));
  if (!state.ok()) return ToGrpcStatus(state.status());
  convert::ToProtoList(state->objects, response->mutable_objects());
  convert::ToProtoList(state->atoms, response->mutable_atoms());
  convert::ToProto(state->usage, response->mutable_usage());
  return grpc::Status::OK;
}

}  // namespace symbolizer::server

#include "server/grounding/grounding_service.h"

#include "proto/convert/convert.h"
#include "server/common/deadline.h"
#include "server/common/metrics.h"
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

// What every RPC does with the backend's answer: the error as a gRPC status, or the usage
// counted in the metrics and written to the reply along with what `fill` copies.
template <typename Grounded, typename Response, typename Fill>
grpc::Status Answer(const absl::StatusOr<Grounded>& grounded, Response* response, Fill fill) {
  if (!grounded.ok()) return ToGrpcStatus(grounded.status());
  const GroundingUsage& usage = grounded->usage;
  Metrics::Get().RecordGrounding(usage.vlm_calls, usage.cache_hits, usage.prompt_tokens,
                                 usage.completion_tokens);
  fill(*grounded);
  convert::ToProto(usage, response->mutable_usage());
  return grpc::Status::OK;
}

}  // namespace

grpc::Status GroundingServiceImpl::GroundObjects(grpc::ServerContext* context,
                                                 const v1::GroundObjectsRequest* request,
                                                 v1::GroundObjectsResponse* response) {
  if (absl::Status ok = CheckObservation(request->observation()); !ok.ok()) return ToGrpcStatus(ok);
  return Answer(grounder_.GroundObjects(convert::FromProto(request->vocabulary()),
                                        convert::FromProto(request->observation()),
                                        DeadlineFromContext(*context)),
                response, [response](const GroundedState& state) {
                  convert::ToProtoList(state.objects, response->mutable_objects());
                });
}

grpc::Status GroundingServiceImpl::GroundPredicates(grpc::ServerContext* context,
                                                    const v1::GroundPredicatesRequest* request,
                                                    v1::GroundPredicatesResponse* response) {
  if (absl::Status ok = CheckObservation(request->observation()); !ok.ok()) return ToGrpcStatus(ok);
  return Answer(grounder_.GroundAtoms(convert::FromProto(request->vocabulary()),
                                      convert::FromProto(request->observation()),
                                      convert::ObjectsFromProto(request->objects()),
                                      DeadlineFromContext(*context)),
                response, [response](const GroundedState& state) {
                  convert::ToProtoList(state.atoms, response->mutable_atoms());
                });
}

grpc::Status GroundingServiceImpl::GroundState(grpc::ServerContext* context,
                                               const v1::GroundStateRequest* request,
                                               v1::GroundStateResponse* response) {
  if (absl::Status ok = CheckObservation(request->observation()); !ok.ok()) return ToGrpcStatus(ok);
  return Answer(grounder_.GroundState(convert::FromProto(request->vocabulary()),
                                      convert::FromProto(request->observation()),
                                      DeadlineFromContext(*context)),
                response, [response](const GroundedState& state) {
                  convert::ToProtoList(state.objects, response->mutable_objects());
                  convert::ToProtoList(state.atoms, response->mutable_atoms());
                });
}

grpc::Status GroundingServiceImpl::GroundGoal(grpc::ServerContext* context,
                                              const v1::GroundGoalRequest* request,
                                              v1::GroundGoalResponse* response) {
  return Answer(grounder_.GroundGoal(
                    convert::FromProto(request->vocabulary()),
                    convert::ObjectsFromProto(request->objects()), request->goal_text(),
                    convert::FromProto(request->observation()), DeadlineFromContext(*context)),
                response, [response](const GroundedGoal& goal) {
                  convert::ToProtoList(goal.literals, response->mutable_literals());
                });
}

grpc::Status GroundingServiceImpl::PredictSuccessor(grpc::ServerContext* context,
                                                    const v1::PredictSuccessorRequest* request,
                                                    v1::PredictSuccessorResponse* response) {
  if (request->action().name().empty()) {
    return ToGrpcStatus(absl::InvalidArgumentError("predict-successor request has no action"));
  }
  return Answer(grounder_.PredictSuccessor(convert::FromProto(request->vocabulary()),
                                           convert::ObjectsFromProto(request->objects()),
                                           convert::AtomsFromProto(request->atoms()),
                                           convert::FromProto(request->action()),
                                           DeadlineFromContext(*context)),
                response, [response](const GroundedState& state) {
                  convert::ToProtoList(state.objects, response->mutable_objects());
                  convert::ToProtoList(state.atoms, response->mutable_atoms());
                });
}

}  // namespace symbolizer::server

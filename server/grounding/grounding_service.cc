#include "server/grounding/grounding_service.h"

#include "absl/strings/str_cat.h"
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
  return convert::CheckObservationSize(observation);
}

// One validation for every input path: what the PDDL parser rejects in a domain or a problem's
// objects (cyclic or unknown types, duplicates), a grounding request is rejected for too.
absl::StatusOr<Vocabulary> VocabularyOf(const v1::Vocabulary& wire) {
  Vocabulary vocabulary = convert::FromProto(wire);
  if (absl::Status ok = vocabulary.Validate(); !ok.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("vocabulary: ", ok.message()));
  }
  return vocabulary;
}

// The vocabulary of a request that carries an observation, once the observation is checked.
template <typename Request>
absl::StatusOr<Vocabulary> ObservedVocabulary(const Request& request) {
  if (absl::Status ok = CheckObservation(request.observation()); !ok.ok()) return ok;
  return VocabularyOf(request.vocabulary());
}

absl::StatusOr<std::vector<Object>> ObjectsOf(
    const Vocabulary& vocabulary, const google::protobuf::RepeatedPtrField<v1::Object>& wire) {
  std::vector<Object> objects = convert::ObjectsFromProto(wire);
  if (absl::Status ok = vocabulary.ValidateObjects(objects); !ok.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("objects: ", ok.message()));
  }
  return objects;
}

// A request's vocabulary (checked by the caller's choice of `vocabulary`) and its objects,
// checked against it: what GroundPredicates, GroundGoal and PredictSuccessor ground over.
struct VocabularyAndObjects {
  Vocabulary vocabulary;
  std::vector<Object> objects;
};
template <typename Request>
absl::StatusOr<VocabularyAndObjects> WithObjects(const Request& request,
                                                 absl::StatusOr<Vocabulary> vocabulary) {
  if (!vocabulary.ok()) return vocabulary.status();
  absl::StatusOr<std::vector<Object>> objects = ObjectsOf(*vocabulary, request.objects());
  if (!objects.ok()) return objects.status();
  return VocabularyAndObjects{std::move(*vocabulary), std::move(*objects)};
}

// What every RPC does with the backend's answer: the error as a gRPC status, or the usage
// counted in the metrics and written to the reply along with what `fill` copies.
template <typename Grounded, typename Response, typename Fill>
grpc::Status Answer(GrounderMetrics& metrics, const absl::StatusOr<Grounded>& grounded,
                    Response* response, Fill fill) {
  if (!grounded.ok()) return ToGrpcStatus(grounded.status());
  const GroundingUsage& usage = grounded->usage;
  metrics.RecordGrounding(usage.vlm_calls, usage.cache_hits, usage.prompt_tokens,
                          usage.completion_tokens);
  fill(*grounded);
  convert::ToProto(usage, response->mutable_usage());
  return grpc::Status::OK;
}

// `fill`s for Answer: copy a grounded state's objects, atoms or both into `response`.
template <typename Response>
auto ObjectsInto(Response* response) {
  return [response](const GroundedState& state) {
    convert::ToProtoList(state.objects, response->mutable_objects());
  };
}
template <typename Response>
auto AtomsInto(Response* response) {
  return [response](const GroundedState& state) {
    convert::ToProtoList(state.atoms, response->mutable_atoms());
  };
}
template <typename Response>
auto ObjectsAndAtomsInto(Response* response) {
  return [response](const GroundedState& state) {
    convert::ToProtoList(state.objects, response->mutable_objects());
    convert::ToProtoList(state.atoms, response->mutable_atoms());
  };
}

// GroundObjects and GroundState: an observation alone grounded by `method`, once the request's
// observation and vocabulary pass their checks.
using ObservationMethod = absl::StatusOr<GroundedState> (Grounder::*)(const Vocabulary&,
                                                                      const Observation&,
                                                                      const CallContext&);
template <typename Request, typename Response, typename Fill>
grpc::Status GroundObservation(Grounder& grounder, ObservationMethod method,
                               GrounderMetrics& metrics, const grpc::ServerContext& context,
                               const Request& request, Response* response, Fill fill) {
  absl::StatusOr<Vocabulary> vocabulary = ObservedVocabulary(request);
  if (!vocabulary.ok()) return ToGrpcStatus(vocabulary.status());
  return Answer(metrics,
                (grounder.*method)(*vocabulary, convert::FromProto(request.observation()),
                                   CallContextOf(context)),
                response, fill);
}

}  // namespace

grpc::Status GroundingServiceImpl::GroundObjects(grpc::ServerContext* context,
                                                 const v1::GroundObjectsRequest* request,
                                                 v1::GroundObjectsResponse* response) {
  return GroundObservation(grounder_, &Grounder::GroundObjects, metrics_, *context, *request,
                           response, ObjectsInto(response));
}

grpc::Status GroundingServiceImpl::GroundPredicates(grpc::ServerContext* context,
                                                    const v1::GroundPredicatesRequest* request,
                                                    v1::GroundPredicatesResponse* response) {
  absl::StatusOr<VocabularyAndObjects> in = WithObjects(*request, ObservedVocabulary(*request));
  if (!in.ok()) return ToGrpcStatus(in.status());
  return Answer(metrics_,
                grounder_.GroundAtoms(in->vocabulary, convert::FromProto(request->observation()),
                                      in->objects, CallContextOf(*context)),
                response, AtomsInto(response));
}

grpc::Status GroundingServiceImpl::GroundState(grpc::ServerContext* context,
                                               const v1::GroundStateRequest* request,
                                               v1::GroundStateResponse* response) {
  return GroundObservation(grounder_, &Grounder::GroundState, metrics_, *context, *request,
                           response, ObjectsAndAtomsInto(response));
}

grpc::Status GroundingServiceImpl::GroundGoal(grpc::ServerContext* context,
                                              const v1::GroundGoalRequest* request,
                                              v1::GroundGoalResponse* response) {
  absl::StatusOr<VocabularyAndObjects> in =
      WithObjects(*request, VocabularyOf(request->vocabulary()));
  if (!in.ok()) return ToGrpcStatus(in.status());
  return Answer(
      metrics_,
      grounder_.GroundGoal(in->vocabulary, in->objects, request->goal_text(),
                           convert::FromProto(request->observation()), CallContextOf(*context)),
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
  absl::StatusOr<VocabularyAndObjects> in =
      WithObjects(*request, VocabularyOf(request->vocabulary()));
  if (!in.ok()) return ToGrpcStatus(in.status());
  return Answer(metrics_,
                grounder_.PredictSuccessor(
                    in->vocabulary, in->objects, convert::AtomsFromProto(request->atoms()),
                    convert::FromProto(request->action()), CallContextOf(*context)),
                response, ObjectsAndAtomsInto(response));
}

grpc::Status GroundingServiceImpl::Describe(grpc::ServerContext* context,
                                            const v1::DescribeGrounderRequest*,
                                            v1::DescribeGrounderResponse* response) {
  absl::StatusOr<GrounderDescription> description = describe_(DeadlineFromContext(*context));
  if (!description.ok()) return ToGrpcStatus(description.status());
  convert::ToProto(*description, response);
  return grpc::Status::OK;
}

}  // namespace symbolizer::server

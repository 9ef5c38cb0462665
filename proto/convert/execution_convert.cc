#include "proto/convert/execution_convert.h"

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "proto/convert/convert.h"

namespace symbolizer::convert {
namespace {

void ToProto(const std::vector<std::vector<Atom>>& states,
             google::protobuf::RepeatedPtrField<v1::StateAtoms>* out) {
  for (const std::vector<Atom>& state : states) ToProtoList(state, out->Add()->mutable_atoms());
}

std::vector<std::vector<Atom>> FromProto(
    const google::protobuf::RepeatedPtrField<v1::StateAtoms>& in) {
  std::vector<std::vector<Atom>> out;
  for (const v1::StateAtoms& state : in) out.push_back(AtomsFromProto(state.atoms()));
  return out;
}

}  // namespace

absl::StatusOr<execution::MonitorOptions> FromProto(const v1::MonitorOptions& in) {
  execution::MonitorOptions out;
  switch (in.compare()) {
    case v1::ATOM_SCOPE_UNSPECIFIED:
    case v1::ATOM_SCOPE_RELEVANT:
      out.compare = execution::AtomScope::kRelevant;
      break;
    case v1::ATOM_SCOPE_ALL:
      out.compare = execution::AtomScope::kAll;
      break;
    default:
      return absl::InvalidArgumentError("unknown MonitorOptions.compare");
  }
  if (in.has_max_replans()) {
    if (in.max_replans().value() < 0) {
      return absl::InvalidArgumentError("MonitorOptions.max_replans is negative");
    }
    out.max_replans = in.max_replans().value();
  }
  out.replan_budget = FromProto(in.replan_budget());
  if (in.has_unreachable_confirmations()) {
    if (in.unreachable_confirmations().value() < 1) {
      return absl::InvalidArgumentError("MonitorOptions.unreachable_confirmations must be >= 1");
    }
    out.unreachable_confirmations = in.unreachable_confirmations().value();
  }
  if (in.has_max_looks()) {
    if (in.max_looks().value() < 1) {
      return absl::InvalidArgumentError("MonitorOptions.max_looks must be >= 1");
    }
    out.max_looks = in.max_looks().value();
  }
  if (in.has_look_margin()) {
    if (in.look_margin().value() < 1) {
      return absl::InvalidArgumentError("MonitorOptions.look_margin must be >= 1");
    }
    out.look_margin = in.look_margin().value();
  }
  return out;
}

void ToProto(const execution::MonitorOptions& in, v1::MonitorOptions* out) {
  out->set_compare(in.compare == execution::AtomScope::kAll ? v1::ATOM_SCOPE_ALL
                                                            : v1::ATOM_SCOPE_RELEVANT);
  out->mutable_max_replans()->set_value(in.max_replans);
  ToProto(in.replan_budget, out->mutable_replan_budget());
  out->mutable_unreachable_confirmations()->set_value(in.unreachable_confirmations);
  out->mutable_max_looks()->set_value(in.max_looks);
  out->mutable_look_margin()->set_value(in.look_margin);
}

absl::StatusOr<execution::StepReport> FromProto(const v1::StepReport& in) {
  execution::StepReport out;
  out.step = in.step();
  out.action_failed = in.action_failed();
  if (in.has_observation()) {
    SYM_RETURN_IF_ERROR(CheckObservationSize(in.observation()));
    out.observation = FromProto(in.observation());
  } else if (in.has_symbolic()) {
    out.atoms = AtomsFromProto(in.symbolic().atoms());
  } else if (!in.action_failed()) {
    return absl::InvalidArgumentError(
        "a report needs an observation, a symbolic state or action_failed");
  }
  return out;
}

v1::SessionStatus ToProto(execution::SessionStatus in) {
  switch (in) {
    case execution::SessionStatus::kRunning:
      return v1::SESSION_STATUS_RUNNING;
    case execution::SessionStatus::kGoalReached:
      return v1::SESSION_STATUS_GOAL_REACHED;
    case execution::SessionStatus::kFailed:
      return v1::SESSION_STATUS_FAILED;
    case execution::SessionStatus::kCancelled:
      return v1::SESSION_STATUS_CANCELLED;
  }
  return v1::SESSION_STATUS_UNSPECIFIED;
}

void ToProto(const execution::SessionUpdate& in, v1::ExecuteResponse* out) {
  out->set_status(ToProto(in.status));
  out->set_reason(in.reason);
  out->set_step(static_cast<uint32_t>(in.step));
  if (in.next_action) ToProto(*in.next_action, out->mutable_next_action());
  if (in.plan_changed) {
    ToProtoList(in.plan, out->mutable_plan()->mutable_actions());
    ToProto(in.predicted, out->mutable_predicted());
  }
  if (in.step > 0) {
    ToProtoList(in.observed, out->mutable_observed()->mutable_atoms());
    ToProtoList(in.divergence.missing, out->mutable_divergence()->mutable_missing());
    ToProtoList(in.divergence.unexpected, out->mutable_divergence()->mutable_unexpected());
  }
  out->set_replanned(in.replanned);
  if (in.replan) {
    v1::ReplanInfo* replan = out->mutable_replan();
    replan->set_outcome(ToProto(in.replan->outcome));
    ToProto(in.replan->stats, replan->mutable_stats());
    replan->set_recompiled(in.replan->recompiled);
  }
  out->set_replans(in.replans);
  ToProto(in.grounding, out->mutable_grounding());
  out->set_look_again(in.look_again);
  out->set_looks(in.looks);
}

execution::SessionUpdate FromProto(const v1::ExecuteResponse& in) {
  execution::SessionUpdate out;
  switch (in.status()) {
    case v1::SESSION_STATUS_GOAL_REACHED:
      out.status = execution::SessionStatus::kGoalReached;
      break;
    case v1::SESSION_STATUS_FAILED:
      out.status = execution::SessionStatus::kFailed;
      break;
    case v1::SESSION_STATUS_CANCELLED:
      out.status = execution::SessionStatus::kCancelled;
      break;
    default:
      out.status = execution::SessionStatus::kRunning;
      break;
  }
  out.reason = in.reason();
  out.step = in.step();
  if (in.has_next_action()) out.next_action = FromProto(in.next_action());
  out.plan_changed = in.has_plan();
  out.plan = ActionsFromProto(in.plan().actions());
  out.predicted = FromProto(in.predicted());
  out.observed = AtomsFromProto(in.observed().atoms());
  out.divergence.missing = AtomsFromProto(in.divergence().missing());
  out.divergence.unexpected = AtomsFromProto(in.divergence().unexpected());
  out.replanned = in.replanned();
  if (in.has_replan()) {
    execution::ReplanInfo& replan = out.replan.emplace();
    replan.outcome = FromProto(in.replan().outcome()).value_or(SearchOutcome::kUnsolvable);
    replan.stats = FromProto(in.replan().stats());
    replan.recompiled = in.replan().recompiled();
  }
  out.replans = in.replans();
  out.grounding = FromProto(in.grounding());
  out.look_again = in.look_again();
  out.looks = in.looks();
  return out;
}

absl::StatusOr<execution::ValidateQuery> FromProto(const v1::ValidateRequest& in) {
  execution::ValidateQuery out;
  out.world = in.world().empty() ? "pddl" : in.world();
  out.world_options_json = in.world_options_json();
  out.domain_pddl = in.domain_pddl();
  switch (in.start_case()) {
    case v1::ValidateRequest::kProblemPddl:
      out.problem_pddl = in.problem_pddl();
      break;
    case v1::ValidateRequest::kSymbolic:
      out.objects = ObjectsFromProto(in.symbolic().objects());
      out.init = AtomsFromProto(in.symbolic().atoms());
      break;
    default:
      return absl::InvalidArgumentError("ValidateRequest has no start");
  }
  out.goal = AtomsFromProto(in.goal_atoms().literals());
  if (static_cast<size_t>(in.plan().actions_size()) > kMaxPlanSteps) {
    return absl::InvalidArgumentError(absl::StrCat("a plan of ", in.plan().actions_size(),
                                                   " steps is longer than the limit of ",
                                                   kMaxPlanSteps, " steps"));
  }
  out.plan = ActionsFromProto(in.plan().actions());
  return out;
}

void ToProto(const execution::Validation& in, v1::ValidateResponse* out) {
  out->set_reaches_goal(in.reaches_goal);
  out->set_steps_applied(static_cast<uint32_t>(in.steps_applied));
  out->set_step_failed(in.step_failed);
  out->set_reason(in.reason);
  ToProto(in.trajectory, out->mutable_trajectory());
  ToProtoList(in.unsatisfied_goal, out->mutable_unsatisfied_goal());
}

}  // namespace symbolizer::convert

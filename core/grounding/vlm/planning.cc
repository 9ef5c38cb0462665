#include "core/grounding/vlm/planning.h"

#include <cmath>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/grounding/vlm/prompts.h"
#include "core/grounding/vlm/reply_parser.h"
#include "core/util/status_macros.h"

namespace symbolizer::vlm {
namespace {

// "(unstack a b)" or "unstack a b" -> {unstack, [a, b]}; names lower-cased.
GroundAction ActionFromText(absl::string_view text) {
  text = absl::StripAsciiWhitespace(text);
  absl::ConsumePrefix(&text, "(");
  absl::ConsumeSuffix(&text, ")");
  GroundAction action;
  for (absl::string_view word :
       absl::StrSplit(text, absl::ByAnyChar(" \t\n,"), absl::SkipEmpty())) {
    std::string w = absl::AsciiStrToLower(word);
    if (action.name.empty()) {
      action.name = std::move(w);
    } else {
      action.args.push_back(std::move(w));
    }
  }
  return action;
}

void AddUsage(GroundingUsage* total, const GroundingUsage& u) {
  if (total == nullptr) return;
  total->vlm_calls += u.vlm_calls;
  total->cache_hits += u.cache_hits;
  total->prompt_tokens += u.prompt_tokens;
  total->completion_tokens += u.completion_tokens;
}

}  // namespace

absl::StatusOr<PlanPrompt> BuildPlanPrompt(const PlanQuery& query, const Provider& provider) {
  SYM_ASSIGN_OR_RETURN(std::vector<Part> scene,
                       ObservationParts(query.observation, query.max_image_side));
  PlanPrompt out;
  out.form = ChoosePlanForm(query.vocabulary, query.objects, query.actions, provider.dialect());
  out.fallback_form = out.form;
  out.prompt = MakePrompt(provider, kPlanningSystemPrompt, "plan", [&](Dialect d) {
    PlanForm form = ChoosePlanForm(query.vocabulary, query.objects, query.actions, d);
    if (d != provider.dialect()) out.fallback_form = form;
    return PlanSchema(query.vocabulary, query.objects, query.actions, d, form);
  });
  out.prompt.messages.push_back(UserWithObservation(
      PlanTaskText(query.vocabulary, query.objects, query.goal), std::move(scene)));
  return out;
}

absl::StatusOr<std::vector<GroundAction>> ParsePlanReply(absl::string_view text) {
  SYM_ASSIGN_OR_RETURN(json root, ParseReplyJson(text));
  auto it = root.find("plan");
  if (it == root.end() || !it->is_array()) {
    return absl::InternalError("VLM reply has no 'plan' array");
  }
  std::vector<GroundAction> plan;
  for (size_t i = 0; i < it->size(); ++i) {
    const json& item = (*it)[i];
    if (item.is_string()) {
      plan.push_back(ActionFromText(item.get<std::string>()));
      continue;
    }
    if (item.is_object() && item.contains("name") && item["name"].is_string()) {
      GroundAction action;
      action.name =
          absl::AsciiStrToLower(absl::StripAsciiWhitespace(item["name"].get<std::string>()));
      bool ok = true;
      if (item.contains("args")) {
        if (!item["args"].is_array()) ok = false;
        for (const json& a : ok ? item["args"] : json::array()) {
          if (!a.is_string()) {
            ok = false;
            break;
          }
          action.args.push_back(
              absl::AsciiStrToLower(absl::StripAsciiWhitespace(a.get<std::string>())));
        }
      }
      if (ok) {
        plan.push_back(std::move(action));
        continue;
      }
    }
    return absl::InternalError(
        absl::StrCat("VLM plan item ", i + 1, " is not an action: ", item.dump().substr(0, 120)));
  }
  return plan;
}

absl::StatusOr<PlanAnswer> RequestPlan(VlmClient& client, const PlanQuery& query,
                                       const Deadline& deadline, GroundingUsage* spent) {
  SYM_ASSIGN_OR_RETURN(PlanPrompt prompt, BuildPlanPrompt(query, client.provider()));
  SYM_ASSIGN_OR_RETURN(Completion completion, client.Complete(prompt.prompt, deadline));
  AddUsage(spent, completion.usage);
  SYM_ASSIGN_OR_RETURN(std::vector<GroundAction> plan, ParsePlanReply(completion.text));
  PlanAnswer answer;
  answer.plan = std::move(plan);
  answer.form = prompt.form;
  answer.usage = completion.usage;
  return answer;
}

absl::StatusOr<Prompt> BuildStateScorePrompt(const StateScoreQuery& query,
                                             const Provider& provider) {
  std::vector<Part> image;
  if (query.image != nullptr) {
    SYM_ASSIGN_OR_RETURN(image, ObservationParts(*query.image, query.max_image_side));
  }
  Prompt prompt = MakePrompt(provider, kPlanningSystemPrompt, "state_score",
                             [](Dialect d) { return StateScoreSchema(d); });
  prompt.messages.push_back(UserWithObservation(
      StateScoreTaskText(query.vocabulary, query.objects, query.state, query.goal),
      std::move(image)));
  return prompt;
}

absl::StatusOr<int64_t> ParseStateScoreReply(absl::string_view text) {
  SYM_ASSIGN_OR_RETURN(json root, ParseReplyJson(text));
  auto it = root.find("steps_to_goal");
  if (it == root.end() || !it->is_number()) {
    return absl::InternalError("VLM reply has no number 'steps_to_goal'");
  }
  const double value = it->get<double>();
  if (!std::isfinite(value)) return absl::InternalError("VLM reply's steps_to_goal is not finite");
  // Far beyond any plan the search could handle, and within the open list's key range.
  constexpr double kMax = 1e6;
  return static_cast<int64_t>(std::llround(std::min(std::max(value, 0.0), kMax)));
}

absl::StatusOr<StateScore> RequestStateScore(VlmClient& client, const StateScoreQuery& query,
                                             const Deadline& deadline, GroundingUsage* spent) {
  SYM_ASSIGN_OR_RETURN(Prompt prompt, BuildStateScorePrompt(query, client.provider()));
  SYM_ASSIGN_OR_RETURN(Completion completion, client.Complete(prompt, deadline));
  AddUsage(spent, completion.usage);
  SYM_ASSIGN_OR_RETURN(int64_t steps, ParseStateScoreReply(completion.text));
  StateScore score;
  score.steps_to_goal = steps;
  score.usage = completion.usage;
  return score;
}

}  // namespace symbolizer::vlm

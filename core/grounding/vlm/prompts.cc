#include "core/grounding/vlm/prompts.h"

#include <utility>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/grounding/vlm/image.h"

namespace symbolizer::vlm {

const char kGroundingSystemPrompt[] =
    "You turn observations of a planning domain into symbols. Answer only with JSON that "
    "follows the given schema. Use only the types, predicates and object names you are given, "
    "exactly as written; never invent or rename anything. Report every fact once, and only "
    "facts that hold. Be exhaustive.";

const char kPlanningSystemPrompt[] =
    "You are a task planner for a robot. Answer only with JSON that follows the given schema. "
    "Use only the actions and object names you are given, exactly as written.";

namespace {

std::string Signature(absl::string_view name, const std::vector<Parameter>& params) {
  std::vector<std::string> parts{std::string(name)};
  for (const Parameter& p : params) parts.push_back(absl::StrCat(p.name, " - ", p.type));
  return absl::StrCat("(", absl::StrJoin(parts, " "), ")");
}

}  // namespace

std::string ObjectList(const std::vector<Object>& objects, const Vocabulary& vocabulary) {
  std::vector<std::string> items;
  for (const Object& o : objects) items.push_back(absl::StrCat(o.name, " - ", o.type));
  for (const Object& o : vocabulary.constants) items.push_back(absl::StrCat(o.name, " - ", o.type));
  return items.empty() ? "(none)" : absl::StrJoin(items, ", ");
}

std::string PredicateList(const Vocabulary& vocabulary, const std::vector<std::string>& names) {
  std::vector<std::string> lines;
  for (const std::string& n : names) {
    const PredicateDef* p = vocabulary.FindPredicate(n);
    if (p != nullptr) lines.push_back(Signature(p->name, p->params));
  }
  return absl::StrJoin(lines, "\n");
}

std::string ActionList(const Vocabulary& vocabulary) {
  std::vector<std::string> lines;
  for (const ActionDef& a : vocabulary.actions) lines.push_back(Signature(a.name, a.params));
  return absl::StrJoin(lines, "\n");
}

std::string TypeList(const Vocabulary& vocabulary) {
  std::vector<std::string> types;
  for (const std::string& t : vocabulary.TypeNames()) {
    if (t != kRootType || vocabulary.types.empty()) types.push_back(t);
  }
  return absl::StrJoin(types, ", ");
}

std::string AtomsLine(const std::vector<Atom>& atoms) {
  std::vector<std::string> items;
  for (const Atom& a : atoms) items.push_back(a.ToString());
  return items.empty() ? "(nothing)" : absl::StrJoin(items, " ");
}

std::string ObjectsTaskText(const Vocabulary& v) {
  return absl::StrCat(
      "Task: list every object in the observation.\nDomain: ", v.domain_name,
      "\nTypes: ", TypeList(v),
      "\nName each object with lower-case letters, digits, '_' or '-', in the naming style of "
      "earlier answers, and give it exactly one of the types.");
}

std::string AtomsTaskText(const Vocabulary& v, const std::vector<Object>& objects,
                          const std::vector<std::string>& predicates) {
  return absl::StrCat(
      "Task: list every atom that holds in the observation.\nObjects: ", ObjectList(objects, v),
      "\nPredicates:\n", PredicateList(v, predicates),
      "\nFor each predicate give the argument tuples (a0, a1, ... in parameter order) that "
      "hold, [] when none does, and true or false for a predicate without parameters.");
}

std::string GoalTaskText(const Vocabulary& v, const std::vector<Object>& objects,
                         const std::vector<std::string>& predicates,
                         const std::string& instruction) {
  return absl::StrCat(
      "Task: turn the instruction into goal literals.\nInstruction: ", instruction,
      "\nObjects: ", ObjectList(objects, v), "\nPredicates:\n", PredicateList(v, predicates),
      "\nFor each predicate list the argument tuples the goal requires, with negated true for a "
      "condition that must not hold; leave out what the goal leaves open.");
}

std::string SuccessorTaskText(const Vocabulary& v, const std::vector<Object>& objects,
                              const std::vector<std::string>& predicates,
                              const std::vector<Atom>& atoms, const GroundAction& action) {
  return absl::StrCat("Task: predict the state after an action.\nObjects: ", ObjectList(objects, v),
                      "\nPredicates:\n", PredicateList(v, predicates),
                      "\nCurrent state: ", AtomsLine(atoms), "\nAction: ", action.ToString(),
                      "\nList every atom that holds after the action, in the same form as above.");
}

std::string PlanTaskText(const Vocabulary& v, const std::vector<Object>& objects,
                         const std::string& goal) {
  return absl::StrCat(
      "Task: give the sequence of actions that takes the observed scene to the goal.\nDomain: ",
      v.domain_name, "\nActions:\n", ActionList(v), "\nObjects: ", ObjectList(objects, v),
      "\nGoal: ", goal,
      "\nAnswer with the whole plan, first action first, each action with its arguments in "
      "parameter order; an empty plan when the goal already holds.");
}

std::string StateScoreTaskText(const Vocabulary& v, const std::vector<Object>& objects,
                               const std::vector<Atom>& state, const std::string& goal) {
  return absl::StrCat(
      "Task: estimate how many actions are still needed to reach the goal from this state.\n"
      "Domain: ",
      v.domain_name, "\nActions:\n", ActionList(v), "\nObjects: ", ObjectList(objects, v),
      "\nState: ", AtomsLine(state), "\nGoal: ", goal,
      "\nAnswer steps_to_goal: the number of actions of the shortest plan you believe reaches "
      "the goal (0 when it already holds).");
}

Message UserText(std::string text) {
  Message m;
  m.parts.push_back(TextPart(std::move(text)));
  return m;
}

Message UserWithObservation(const std::string& text, std::vector<Part> observation) {
  Message m;
  m.parts.push_back(TextPart(text));
  for (Part& p : observation) m.parts.push_back(std::move(p));
  return m;
}

Message AssistantJson(const json& answer) {
  Message m;
  m.assistant = true;
  m.parts.push_back(TextPart(answer.dump()));
  return m;
}

absl::StatusOr<std::vector<Part>> ObservationParts(const Observation& observation,
                                                   int max_image_side) {
  if (!observation.has_image()) {
    if (observation.text.empty()) {
      return absl::InvalidArgumentError("observation has neither an image nor a text");
    }
    return std::vector<Part>{TextPart(absl::StrCat("Observation:\n", observation.text))};
  }
  absl::StatusOr<PreparedImage> prepared = PrepareImage(observation.image, max_image_side);
  if (!prepared.ok()) return prepared.status();
  std::string base64 = absl::Base64Escape(prepared->bytes);
  return std::vector<Part>{
      ImagePart(std::move(prepared->bytes), prepared->mime_type, std::move(base64))};
}

}  // namespace symbolizer::vlm

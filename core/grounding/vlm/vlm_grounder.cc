#include "core/grounding/vlm/vlm_grounder.h"

#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/grounding/vlm/examples.h"
#include "core/grounding/vlm/image.h"
#include "core/grounding/vlm/provider.h"
#include "core/grounding/vlm/reply_cache.h"
#include "core/grounding/vlm/reply_parser.h"
#include "core/grounding/vlm/schema.h"
#include "core/util/status_macros.h"

namespace symbolizer {
namespace {

using vlm::Dialect;
using vlm::Example;
using vlm::ImagePart;
using vlm::TextPart;
using vlm::json;
using vlm::Message;
using vlm::Part;
using vlm::Prompt;

constexpr char kSystemPrompt[] =
    "You turn observations of a planning domain into symbols. Answer only with JSON that "
    "follows the given schema. Use only the types, predicates and object names you are given, "
    "exactly as written; never invent or rename anything. Report every fact once, and only "
    "facts that hold. Be exhaustive.";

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
    if (p == nullptr) continue;
    std::vector<std::string> parts{p->name};
    for (const Parameter& param : p->params) parts.push_back(absl::StrCat(param.name, " - ", param.type));
    lines.push_back(absl::StrCat("(", absl::StrJoin(parts, " "), ")"));
  }
  return absl::StrJoin(lines, "\n");
}

std::string TypeList(const Vocabulary& vocabulary) {
  std::vector<std::string> types;
  for (const std::string& t : vocabulary.TypeNames()) {
    if (t != kRootType || vocabulary.types.empty()) types.push_back(t);
  }
  return absl::StrJoin(types, ", ");
}

// The same wording for example turns and the query, so the examples show exactly the task.
std::string ObjectsText(const Vocabulary& v) {
  return absl::StrCat(
      "Task: list every object in the observation.\nDomain: ", v.domain_name,
      "\nTypes: ", TypeList(v),
      "\nName each object with lower-case letters, digits, '_' or '-', in the naming style of "
      "earlier answers, and give it exactly one of the types.");
}

std::string AtomsText(const Vocabulary& v, const std::vector<Object>& objects,
                      const std::vector<std::string>& predicates) {
  return absl::StrCat(
      "Task: list every atom that holds in the observation.\nObjects: ", ObjectList(objects, v),
      "\nPredicates:\n", PredicateList(v, predicates),
      "\nFor each predicate give the argument tuples (a0, a1, ... in parameter order) that "
      "hold, [] when none does, and true or false for a predicate without parameters.");
}

std::string GoalText(const Vocabulary& v, const std::vector<Object>& objects,
                     const std::vector<std::string>& predicates, const std::string& instruction) {
  return absl::StrCat(
      "Task: turn the instruction into goal literals.\nInstruction: ", instruction,
      "\nObjects: ", ObjectList(objects, v), "\nPredicates:\n", PredicateList(v, predicates),
      "\nFor each predicate list the argument tuples the goal requires, with negated true for a "
      "condition that must not hold; leave out what the goal leaves open.");
}

std::string AtomsLine(const std::vector<Atom>& atoms) {
  std::vector<std::string> items;
  for (const Atom& a : atoms) items.push_back(a.ToString());
  return items.empty() ? "(nothing)" : absl::StrJoin(items, " ");
}

void AddUsage(GroundingUsage* total, const GroundingUsage& u) {
  total->vlm_calls += u.vlm_calls;
  total->cache_hits += u.cache_hits;
  total->prompt_tokens += u.prompt_tokens;
  total->completion_tokens += u.completion_tokens;
}

Message UserText(std::string text) {
  Message m;
  m.parts.push_back(TextPart(std::move(text)));
  return m;
}

Message Assistant(const json& answer) {
  Message m;
  m.assistant = true;
  m.parts.push_back(TextPart(answer.dump()));
  return m;
}

class VlmGrounder : public Grounder {
 public:
  VlmGrounder(VlmConfig config, std::unique_ptr<vlm::VlmClient> client,
              std::optional<vlm::ExampleSet> examples, VlmGrounderOptions options)
      : config_(std::move(config)),
        client_(std::move(client)),
        examples_(std::move(examples)),
        options_(std::move(options)) {}

  absl::StatusOr<GroundedState> GroundObjects(const Vocabulary& vocabulary,
                                              const Observation& observation,
                                              const Deadline& deadline) override {
    SYM_ASSIGN_OR_RETURN(std::vector<const Example*> examples,
                         Examples(vocabulary, observation, false));
    SYM_ASSIGN_OR_RETURN(std::vector<Part> query, ObservationParts(observation));
    Prompt prompt;
    prompt.system = kSystemPrompt;
    prompt.schema_name = "objects";
    prompt.schema = vlm::ObjectsSchema(vocabulary, client_->dialect());
    if (auto fb = client_->provider().fallback_dialect()) {
      prompt.fallback_schema = vlm::ObjectsSchema(vocabulary, *fb);
    }
    std::string text = ObjectsText(vocabulary);
    for (const Example* ex : examples) {
      prompt.messages.push_back(WithObservation(text, ExampleParts(*ex)));
      prompt.messages.push_back(Assistant(vlm::ObjectsAnswer(ex->objects)));
    }
    prompt.messages.push_back(WithObservation(text, std::move(query)));
    SYM_ASSIGN_OR_RETURN(vlm::Completion completion, client_->Complete(prompt, deadline));
    SYM_ASSIGN_OR_RETURN(vlm::ParsedObjects parsed,
                         vlm::ParseObjectsReply(completion.text, vocabulary));
    GroundedState state;
    state.objects = std::move(parsed.objects);
    state.diagnostics = std::move(parsed.diagnostics);
    state.usage = completion.usage;
    return state;
  }

  absl::StatusOr<GroundedState> GroundAtoms(const Vocabulary& vocabulary,
                                            const Observation& observation,
                                            const std::vector<Object>& objects,
                                            const Deadline& deadline) override {
    SYM_ASSIGN_OR_RETURN(std::vector<const Example*> examples,
                         Examples(vocabulary, observation, false));
    SYM_ASSIGN_OR_RETURN(std::vector<Part> query, ObservationParts(observation));
    GroundedState state;
    state.objects = objects;
    SYM_ASSIGN_OR_RETURN(std::vector<vlm::AtomsSchemaPart> parts,
                         vlm::PlanAtomsSchemas(vocabulary, objects, client_->dialect(), false));
    for (size_t i = 0; i < parts.size(); ++i) {
      const vlm::AtomsSchemaPart& part = parts[i];
      Prompt prompt;
      prompt.system = kSystemPrompt;
      prompt.schema_name = parts.size() == 1 ? "atoms" : absl::StrCat("atoms_", i + 1);
      prompt.schema = part.schema;
      prompt.fallback_schema = Fallback(vocabulary, objects, part, false);
      for (const Example* ex : examples) {
        prompt.messages.push_back(
            WithObservation(AtomsText(vocabulary, ex->objects, part.predicates), ExampleParts(*ex)));
        prompt.messages.push_back(
            Assistant(vlm::AtomsAnswer(vocabulary, part.predicates, ex->atoms, false)));
      }
      prompt.messages.push_back(
          WithObservation(AtomsText(vocabulary, objects, part.predicates), query));
      SYM_ASSIGN_OR_RETURN(vlm::Completion completion, client_->Complete(prompt, deadline));
      SYM_ASSIGN_OR_RETURN(vlm::ParsedAtoms parsed,
                           vlm::ParseAtomsReply(completion.text, vocabulary, objects, false));
      Merge(&state.atoms, &state.diagnostics, std::move(parsed), part.predicates);
      AddUsage(&state.usage, completion.usage);
    }
    return state;
  }

  absl::StatusOr<GroundedGoal> GroundGoal(const Vocabulary& vocabulary,
                                          const std::vector<Object>& objects,
                                          const std::string& goal_text,
                                          const Observation& observation,
                                          const Deadline& deadline) override {
    if (goal_text.empty()) return absl::InvalidArgumentError("goal text is empty");
    // Goals are grounded from the instruction text alone (as in the reference), so the example
    // turns carry no images either; the observation only excludes its own problem.
    SYM_ASSIGN_OR_RETURN(std::vector<const Example*> examples,
                         Examples(vocabulary, observation, true));
    GroundedGoal goal;
    SYM_ASSIGN_OR_RETURN(std::vector<vlm::AtomsSchemaPart> parts,
                         vlm::PlanAtomsSchemas(vocabulary, objects, client_->dialect(), true));
    for (size_t i = 0; i < parts.size(); ++i) {
      const vlm::AtomsSchemaPart& part = parts[i];
      Prompt prompt;
      prompt.system = kSystemPrompt;
      prompt.schema_name = parts.size() == 1 ? "goal" : absl::StrCat("goal_", i + 1);
      prompt.schema = part.schema;
      prompt.fallback_schema = Fallback(vocabulary, objects, part, true);
      for (const Example* ex : examples) {
        prompt.messages.push_back(
            UserText(GoalText(vocabulary, ex->objects, part.predicates, ex->instruction)));
        prompt.messages.push_back(
            Assistant(vlm::AtomsAnswer(vocabulary, part.predicates, ex->goal, true)));
      }
      prompt.messages.push_back(UserText(GoalText(vocabulary, objects, part.predicates, goal_text)));
      SYM_ASSIGN_OR_RETURN(vlm::Completion completion, client_->Complete(prompt, deadline));
      SYM_ASSIGN_OR_RETURN(vlm::ParsedAtoms parsed,
                           vlm::ParseAtomsReply(completion.text, vocabulary, objects, true));
      Merge(&goal.literals, &goal.diagnostics, std::move(parsed), part.predicates);
      AddUsage(&goal.usage, completion.usage);
    }
    return goal;
  }

  absl::StatusOr<GroundedState> PredictSuccessor(const Vocabulary& vocabulary,
                                                 const std::vector<Object>& objects,
                                                 const std::vector<Atom>& atoms,
                                                 const GroundAction& action,
                                                 const Deadline& deadline) override {
    if (vocabulary.FindAction(action.name) == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown action '", action.name, "' in ", action.ToString()));
    }
    GroundedState state;
    state.objects = objects;
    SYM_ASSIGN_OR_RETURN(std::vector<vlm::AtomsSchemaPart> parts,
                         vlm::PlanAtomsSchemas(vocabulary, objects, client_->dialect(), false));
    for (size_t i = 0; i < parts.size(); ++i) {
      const vlm::AtomsSchemaPart& part = parts[i];
      Prompt prompt;
      prompt.system = kSystemPrompt;
      prompt.schema_name = parts.size() == 1 ? "successor" : absl::StrCat("successor_", i + 1);
      prompt.schema = part.schema;
      prompt.fallback_schema = Fallback(vocabulary, objects, part, false);
      prompt.messages.push_back(UserText(absl::StrCat(
          "Task: predict the state after an action.\nObjects: ", ObjectList(objects, vocabulary),
          "\nPredicates:\n", PredicateList(vocabulary, part.predicates),
          "\nCurrent state: ", AtomsLine(atoms), "\nAction: ", action.ToString(),
          "\nList every atom that holds after the action, in the same form as above.")));
      SYM_ASSIGN_OR_RETURN(vlm::Completion completion, client_->Complete(prompt, deadline));
      SYM_ASSIGN_OR_RETURN(vlm::ParsedAtoms parsed,
                           vlm::ParseAtomsReply(completion.text, vocabulary, objects, false));
      Merge(&state.atoms, &state.diagnostics, std::move(parsed), part.predicates);
      AddUsage(&state.usage, completion.usage);
    }
    return state;
  }

 private:
  json Fallback(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                const vlm::AtomsSchemaPart& part, bool literals) const {
    std::optional<Dialect> fb = client_->provider().fallback_dialect();
    if (!fb.has_value()) return json();
    return vlm::AtomsSchema(vocabulary, objects, *fb,
                            vlm::AtomsSchemaOptions{literals, part.string_args, part.predicates});
  }

  // Atoms of predicates outside the part asked for are dropped: another part owns them.
  static void Merge(std::vector<Atom>* atoms, std::vector<std::string>* diagnostics,
                    vlm::ParsedAtoms parsed, const std::vector<std::string>& predicates) {
    for (Atom& a : parsed.atoms) {
      if (std::find(predicates.begin(), predicates.end(), a.predicate) == predicates.end()) {
        diagnostics->push_back(absl::StrCat("dropped ", a.ToString(), ": not asked for"));
        continue;
      }
      atoms->push_back(std::move(a));
    }
    for (std::string& d : parsed.diagnostics) diagnostics->push_back(std::move(d));
  }

  absl::StatusOr<std::vector<const Example*>> Examples(const Vocabulary& vocabulary,
                                                       const Observation& observation,
                                                       bool need_instruction) const {
    if (!examples_.has_value() || config_.num_examples <= 0) {
      return std::vector<const Example*>();
    }
    if (!vocabulary.domain_name.empty() && !examples_->domain_name.empty() &&
        vocabulary.domain_name != examples_->domain_name) {
      return absl::FailedPreconditionError(
          absl::StrCat("the examples in ", config_.examples_dir, " are for domain '",
                       examples_->domain_name, "', not '", vocabulary.domain_name, "'"));
    }
    return vlm::SelectExamples(*examples_, config_.num_examples, observation,
                               options_.exclude_problem, static_cast<uint64_t>(config_.seed),
                               need_instruction);
  }

  static std::vector<Part> ExampleParts(const Example& ex) {
    if (!ex.image.empty()) return {ImagePart(ex.image, ex.mime_type, ex.image_base64)};
    return {TextPart(absl::StrCat("Observation:\n", ex.text))};
  }

  static Message WithObservation(const std::string& text, std::vector<Part> observation) {
    Message m;
    m.parts.push_back(TextPart(text));
    for (Part& p : observation) m.parts.push_back(std::move(p));
    return m;
  }

  // The query's observation as prompt parts; the prepared image is memoised so the two stages
  // of one observation decode and encode it once.
  absl::StatusOr<std::vector<Part>> ObservationParts(const Observation& observation) {
    if (!observation.has_image()) {
      if (observation.text.empty()) {
        return absl::InvalidArgumentError("observation has neither an image nor a text");
      }
      return std::vector<Part>{TextPart(absl::StrCat("Observation:\n", observation.text))};
    }
    std::string sha = vlm::Sha256Hex(observation.image);
    std::lock_guard<std::mutex> lock(image_mu_);
    if (sha != last_image_sha_) {
      absl::StatusOr<vlm::PreparedImage> prepared =
          vlm::PrepareImage(observation.image, options_.max_image_side);
      if (!prepared.ok()) return prepared.status();
      last_image_ = *std::move(prepared);
      last_image_base64_ = absl::Base64Escape(last_image_.bytes);
      last_image_sha_ = sha;
    }
    return std::vector<Part>{
        ImagePart(last_image_.bytes, last_image_.mime_type, last_image_base64_)};
  }

  VlmConfig config_;
  std::unique_ptr<vlm::VlmClient> client_;
  std::optional<vlm::ExampleSet> examples_;
  VlmGrounderOptions options_;
  std::mutex image_mu_;
  std::string last_image_sha_;
  vlm::PreparedImage last_image_;
  std::string last_image_base64_;
};

}  // namespace

absl::StatusOr<std::unique_ptr<Grounder>> MakeVlmGrounder(const VlmConfig& config) {
  return MakeVlmGrounder(config, VlmGrounderOptions{});
}

absl::StatusOr<std::unique_ptr<Grounder>> MakeVlmGrounder(const VlmConfig& config,
                                                          VlmGrounderOptions options) {
  SYM_ASSIGN_OR_RETURN(std::string provider_name, vlm::ResolveProviderName(config));
  SYM_ASSIGN_OR_RETURN(vlm::CacheMode cache_mode, vlm::ParseCacheMode(config.cache_mode));
  if (config.base_url.empty()) {
    return absl::InvalidArgumentError("VLM base URL is empty (openai: the root ending in /v1)");
  }
  if (config.model.empty()) return absl::InvalidArgumentError("VLM model name is empty");
  if (config.timeout_seconds <= 0) {
    return absl::InvalidArgumentError("VLM timeout must be positive");
  }
  if (config.max_tokens <= 0) return absl::InvalidArgumentError("VLM max tokens must be positive");
  if (config.max_retries < 0) return absl::InvalidArgumentError("VLM max retries is negative");
  if (config.num_examples < 0) return absl::InvalidArgumentError("number of examples is negative");
  if (config.num_examples > 0 && config.examples_dir.empty()) {
    return absl::InvalidArgumentError("in-context examples requested but no examples folder");
  }
  std::unique_ptr<vlm::ReplyCache> cache;
  if (cache_mode != vlm::CacheMode::kOff) {
    if (config.cache_dir.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("cache mode ", config.cache_mode, " needs a cache directory"));
    }
    SYM_ASSIGN_OR_RETURN(cache, vlm::ReplyCache::Open(config.cache_dir, cache_mode));
  }
  // Replaying needs no key: the request never leaves the process.
  std::string key;
  if (cache_mode != vlm::CacheMode::kReplay) {
    SYM_ASSIGN_OR_RETURN(key, vlm::ResolveApiKey(config));
  }
  vlm::ProviderSettings settings{provider_name,      config.base_url, config.model, key,
                                 config.temperature, config.seed,     config.max_tokens};
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<vlm::Provider> provider, vlm::MakeProvider(settings));
  std::optional<vlm::ExampleSet> examples;
  if (!config.examples_dir.empty() && config.num_examples > 0) {
    SYM_ASSIGN_OR_RETURN(examples, vlm::LoadExamples(config.examples_dir, options.max_image_side));
  }
  std::unique_ptr<vlm::HttpTransport> transport = std::move(options.transport);
  if (transport == nullptr) transport = vlm::MakeCurlTransport();
  vlm::RetryPolicy retry;
  retry.max_retries = config.max_retries;
  retry.base_delay = options.retry_base_delay;
  retry.max_delay = options.retry_max_delay;
  auto client = std::make_unique<vlm::VlmClient>(
      std::move(provider), std::move(transport), std::move(cache), retry,
      absl::Seconds(config.timeout_seconds), static_cast<uint64_t>(config.seed));
  return std::unique_ptr<Grounder>(std::make_unique<VlmGrounder>(
      config, std::move(client), std::move(examples), std::move(options)));
}

}  // namespace symbolizer

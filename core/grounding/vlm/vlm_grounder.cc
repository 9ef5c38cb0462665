#include "core/grounding/vlm/vlm_grounder.h"

#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/grounding/vlm/examples.h"
#include "core/grounding/vlm/image.h"
#include "core/grounding/vlm/prompts.h"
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
using vlm::json;
using vlm::Message;
using vlm::Part;
using vlm::Prompt;
using vlm::TextPart;

void AddUsage(GroundingUsage* total, const GroundingUsage& u) {
  total->vlm_calls += u.vlm_calls;
  total->cache_hits += u.cache_hits;
  total->prompt_tokens += u.prompt_tokens;
  total->completion_tokens += u.completion_tokens;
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
                                              const CallContext& call) override {
    SYM_ASSIGN_OR_RETURN(std::vector<const Example*> examples,
                         Examples(vocabulary, observation, false));
    SYM_ASSIGN_OR_RETURN(std::vector<Part> query, ObservationParts(observation));
    Prompt prompt = vlm::MakePrompt(client_->provider(), vlm::kGroundingSystemPrompt, "objects",
                                    [&](Dialect d) { return vlm::ObjectsSchema(vocabulary, d); });
    std::string text = vlm::ObjectsTaskText(vocabulary);
    for (const Example* ex : examples) {
      prompt.messages.push_back(vlm::UserWithObservation(text, ExampleParts(*ex)));
      prompt.messages.push_back(vlm::AssistantJson(vlm::ObjectsAnswer(ex->objects)));
    }
    prompt.messages.push_back(vlm::UserWithObservation(text, std::move(query)));
    SYM_ASSIGN_OR_RETURN(vlm::Completion completion, client_->Complete(prompt, call.deadline));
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
                                            const CallContext& call) override {
    SYM_ASSIGN_OR_RETURN(std::vector<const Example*> examples,
                         Examples(vocabulary, observation, false));
    SYM_ASSIGN_OR_RETURN(std::vector<Part> query, ObservationParts(observation));
    GroundedState state;
    state.objects = objects;
    SYM_RETURN_IF_ERROR(AskAtoms(
        vocabulary, objects, /*literals=*/false, "atoms", call.deadline,
        [&](const std::vector<std::string>& predicates) {
          std::vector<Message> messages;
          for (const Example* ex : examples) {
            messages.push_back(vlm::UserWithObservation(
                vlm::AtomsTaskText(vocabulary, ex->objects, predicates), ExampleParts(*ex)));
            messages.push_back(
                vlm::AssistantJson(vlm::AtomsAnswer(vocabulary, predicates, ex->atoms, false)));
          }
          messages.push_back(
              vlm::UserWithObservation(vlm::AtomsTaskText(vocabulary, objects, predicates), query));
          return messages;
        },
        &state.atoms, &state.diagnostics, &state.usage));
    return state;
  }

  absl::StatusOr<GroundedGoal> GroundGoal(const Vocabulary& vocabulary,
                                          const std::vector<Object>& objects,
                                          const std::string& goal_text,
                                          const Observation& observation,
                                          const CallContext& call) override {
    if (goal_text.empty()) return absl::InvalidArgumentError("goal text is empty");
    // Goals are grounded from the instruction text alone (as in the reference), so the example
    // turns carry no images either; the observation only excludes its own problem.
    SYM_ASSIGN_OR_RETURN(std::vector<const Example*> examples,
                         Examples(vocabulary, observation, true));
    GroundedGoal goal;
    SYM_RETURN_IF_ERROR(AskAtoms(
        vocabulary, objects, /*literals=*/true, "goal", call.deadline,
        [&](const std::vector<std::string>& predicates) {
          std::vector<Message> messages;
          for (const Example* ex : examples) {
            messages.push_back(vlm::UserText(
                vlm::GoalTaskText(vocabulary, ex->objects, predicates, ex->instruction)));
            messages.push_back(
                vlm::AssistantJson(vlm::AtomsAnswer(vocabulary, predicates, ex->goal, true)));
          }
          messages.push_back(
              vlm::UserText(vlm::GoalTaskText(vocabulary, objects, predicates, goal_text)));
          return messages;
        },
        &goal.literals, &goal.diagnostics, &goal.usage));
    return goal;
  }

  absl::StatusOr<GroundedState> PredictSuccessor(const Vocabulary& vocabulary,
                                                 const std::vector<Object>& objects,
                                                 const std::vector<Atom>& atoms,
                                                 const GroundAction& action,
                                                 const CallContext& call) override {
    if (vocabulary.FindAction(action.name) == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown action '", action.name, "' in ", action.ToString()));
    }
    GroundedState state;
    state.objects = objects;
    SYM_RETURN_IF_ERROR(AskAtoms(
        vocabulary, objects, /*literals=*/false, "successor", call.deadline,
        [&](const std::vector<std::string>& predicates) {
          return std::vector<Message>{vlm::UserText(
              vlm::SuccessorTaskText(vocabulary, objects, predicates, atoms, action))};
        },
        &state.atoms, &state.diagnostics, &state.usage));
    return state;
  }

 private:
  // One completion per part of the (possibly split) atoms schema: `messages(predicates)` builds
  // the turns for a part; replies are checked, merged into `atoms`, and their cost added up.
  template <typename BuildMessages>
  absl::Status AskAtoms(const Vocabulary& vocabulary, const std::vector<Object>& objects,
                        bool literals, absl::string_view schema_name, const Deadline& deadline,
                        BuildMessages&& messages, std::vector<Atom>* atoms,
                        std::vector<std::string>* diagnostics, GroundingUsage* usage) {
    SYM_ASSIGN_OR_RETURN(std::vector<vlm::AtomsSchemaPart> parts,
                         vlm::PlanAtomsSchemas(vocabulary, objects, client_->dialect(), literals));
    for (size_t i = 0; i < parts.size(); ++i) {
      const vlm::AtomsSchemaPart& part = parts[i];
      Prompt prompt = vlm::MakePrompt(
          client_->provider(), vlm::kGroundingSystemPrompt,
          parts.size() == 1 ? std::string(schema_name) : absl::StrCat(schema_name, "_", i + 1),
          [&](Dialect d) {
            // The primary dialect's part is already built (and measured).
            if (d == client_->dialect()) return part.schema;
            return vlm::AtomsSchema(
                vocabulary, objects, d,
                vlm::AtomsSchemaOptions{literals, part.string_args, part.predicates});
          });
      prompt.messages = messages(part.predicates);
      SYM_ASSIGN_OR_RETURN(vlm::Completion completion, client_->Complete(prompt, deadline));
      SYM_ASSIGN_OR_RETURN(vlm::ParsedAtoms parsed,
                           vlm::ParseAtomsReply(completion.text, vocabulary, objects, literals));
      Merge(atoms, diagnostics, std::move(parsed), part.predicates);
      AddUsage(usage, completion.usage);
    }
    return absl::OkStatus();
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
      return absl::FailedPreconditionError(absl::StrCat("the examples in ", config_.examples_dir,
                                                        " are for domain '", examples_->domain_name,
                                                        "', not '", vocabulary.domain_name, "'"));
    }
    return vlm::SelectExamples(*examples_, config_.num_examples, observation,
                               options_.exclude_problem, static_cast<uint64_t>(config_.seed),
                               need_instruction);
  }

  static std::vector<Part> ExampleParts(const Example& ex) {
    if (!ex.image.empty()) return {ImagePart(ex.image, ex.mime_type, ex.image_base64)};
    return {TextPart(absl::StrCat("Observation:\n", ex.text))};
  }

  // The query's observation as prompt parts. The prepared image is memoised, so the two stages
  // of one observation decode and encode it once, and so are images that failed to decode, so a
  // bad image sent again is refused at the cost of a hash. The lock guards only the memos:
  // images are decoded outside it, each call its own.
  absl::StatusOr<std::vector<Part>> ObservationParts(const Observation& observation) {
    if (!observation.has_image()) {
      if (observation.text.empty()) {
        return absl::InvalidArgumentError("observation has neither an image nor a text");
      }
      return std::vector<Part>{TextPart(absl::StrCat("Observation:\n", observation.text))};
    }
    std::string sha = vlm::Sha256Hex(observation.image);
    {
      std::lock_guard<std::mutex> lock(image_mu_);
      if (last_image_ != nullptr && sha == last_image_->sha) return last_image_->parts;
      for (const auto& [failed_sha, status] : failed_images_) {
        if (failed_sha == sha) return status;
      }
    }
    absl::StatusOr<vlm::PreparedImage> prepared =
        vlm::PrepareImage(observation.image, options_.max_image_side, config_.max_image_pixels);
    std::lock_guard<std::mutex> lock(image_mu_);
    if (!prepared.ok()) {
      if (failed_images_.size() >= kFailedImagesKept) failed_images_.pop_front();
      failed_images_.emplace_back(std::move(sha), prepared.status());
      return prepared.status();
    }
    auto memo = std::make_shared<PreparedParts>();
    memo->sha = std::move(sha);
    std::string base64 = absl::Base64Escape(prepared->bytes);
    memo->parts = {ImagePart(std::move(prepared->bytes), prepared->mime_type, std::move(base64))};
    last_image_ = memo;
    return memo->parts;
  }

  VlmConfig config_;
  std::unique_ptr<vlm::VlmClient> client_;
  std::optional<vlm::ExampleSet> examples_;
  VlmGrounderOptions options_;
  // The last image prepared, as prompt parts.
  struct PreparedParts {
    std::string sha;
    std::vector<Part> parts;
  };
  static constexpr size_t kFailedImagesKept = 64;
  std::mutex image_mu_;
  std::shared_ptr<const PreparedParts> last_image_;  // guarded by image_mu_
  // The hashes of the last images that failed to decode, with why (guarded by image_mu_).
  std::deque<std::pair<std::string, absl::Status>> failed_images_;
};

}  // namespace

absl::StatusOr<std::unique_ptr<Grounder>> MakeVlmGrounder(const VlmConfig& config) {
  return MakeVlmGrounder(config, VlmGrounderOptions{});
}

absl::StatusOr<std::unique_ptr<Grounder>> MakeVlmGrounder(const VlmConfig& config,
                                                          VlmGrounderOptions options) {
  if (config.num_examples < 0) return absl::InvalidArgumentError("number of examples is negative");
  if (config.num_examples > 0 && config.examples_dir.empty()) {
    return absl::InvalidArgumentError("in-context examples requested but no examples folder");
  }
  vlm::VlmClientOptions client_options;
  client_options.transport = std::move(options.transport);
  client_options.retry_base_delay = options.retry_base_delay;
  client_options.retry_max_delay = options.retry_max_delay;
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<vlm::VlmClient> client,
                       vlm::MakeVlmClient(config, std::move(client_options)));
  std::optional<vlm::ExampleSet> examples;
  if (!config.examples_dir.empty() && config.num_examples > 0) {
    SYM_ASSIGN_OR_RETURN(examples, vlm::LoadExamples(config.examples_dir, options.max_image_side));
  }
  return std::unique_ptr<Grounder>(std::make_unique<VlmGrounder>(
      config, std::move(client), std::move(examples), std::move(options)));
}

}  // namespace symbolizer

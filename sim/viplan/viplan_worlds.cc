#include "sim/viplan/viplan_worlds.h"

#include <limits>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/image/image_codec.h"
#include "core/util/status_macros.h"
#include "sim/pddl/pddl_world.h"
#include "sim/viplan/household.h"
#include "sim/viplan/viplan_data.h"
#include "sim/viplan/viplan_render.h"

namespace symbolizer::sim {
namespace {

absl::Status CheckSize(const RenderOptions& options) {
  if (options.width < 0 || options.height < 0 || options.width > 8192 || options.height > 8192) {
    return absl::InvalidArgumentError("render size must be between 0 and 8192 pixels");
  }
  return absl::OkStatus();
}

cv::Size Resolve(const RenderOptions& options, cv::Size default_size) {
  int w = options.width, h = options.height;
  if (w <= 0 && h <= 0) return default_size;
  if (w <= 0) w = std::max(1, h * default_size.width / default_size.height);
  if (h <= 0) h = std::max(1, w * default_size.height / default_size.width);
  return cv::Size(w, h);
}

class ColumnsTask final : public WrappedPddlTask {
 public:
  explicit ColumnsTask(std::shared_ptr<const PddlTask> pddl)
      : WrappedPddlTask(std::move(pddl)),
        style_(viplan::MakeColumnsStyle(pddl_->info().vocabulary, pddl_->problem().objects,
                                        pddl_->problem().init)) {}

  absl::StatusOr<Observation> Render(StateView state, const RenderOptions& options) const override {
    SYM_RETURN_IF_ERROR(pddl_->CheckState(state));
    SYM_RETURN_IF_ERROR(CheckSize(options));
    SYM_ASSIGN_OR_RETURN(const image::ImageFormat format, image::ParseImageFormat(options.format));
    Observation obs;
    obs.truth = Truth(state);
    const cv::Mat image = viplan::RenderColumns(
        style_, obs.truth->atoms,
        Resolve(options, cv::Size(viplan::kBlocksWidth, viplan::kBlocksHeight)));
    SYM_ASSIGN_OR_RETURN(obs.image, image::EncodeImage(image, format));
    obs.mime_type = std::string(image::MimeType(format));
    return obs;
  }

 private:
  viplan::ColumnsStyle style_;
};

class HouseholdTask final : public WrappedPddlTask {
 public:
  explicit HouseholdTask(std::shared_ptr<const PddlTask> pddl)
      : WrappedPddlTask(std::move(pddl)),
        completed_(viplan::WriteHouseholdProblem(pddl_->domain(), pddl_->problem())) {}
  std::string CompletedProblemPddl() const override { return completed_; }

  absl::StatusOr<Observation> Render(StateView state, const RenderOptions&) const override {
    SYM_RETURN_IF_ERROR(pddl_->CheckState(state));
    Observation obs;
    obs.truth = Truth(state);
    obs.text = viplan::DescribeHousehold(info().vocabulary, info().objects, obs.truth->atoms);
    return obs;
  }

 private:
  std::string completed_;  // the problem with its completed :init
};

absl::Status NeedPredicate(const Vocabulary& v, absl::string_view world, absl::string_view name,
                           size_t arity) {
  const PredicateDef* p = v.FindPredicate(name);
  if (p == nullptr || p->params.size() != arity) {
    return absl::InvalidArgumentError(
        absl::StrCat(world, " needs predicate (", name, ") with ", arity, " argument(s); domain '",
                     v.domain_name,
                     "' has none; use the built-in ViPlan domain (empty domain) or world 'pddl'"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::string_view ViplanBlocksWorld::BuiltinDomain() const { return viplan::ViplanBlocksDomain(); }

absl::StatusOr<std::shared_ptr<const WorldTask>> ViplanBlocksWorld::DoCompile(
    const TaskSpec& spec, const Options& options, const CompileBudget& budget) const {
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const PddlTask> pddl,
                       PddlTask::CompileWithBuiltinDomain(spec, BuiltinDomain(), options, budget));
  const Vocabulary& v = pddl->info().vocabulary;
  SYM_RETURN_IF_ERROR(NeedPredicate(v, "viplan-blocks", "on", 2));
  SYM_RETURN_IF_ERROR(NeedPredicate(v, "viplan-blocks", "incolumn", 2));
  if (!v.HasType("column") || !v.HasType("block")) {
    return absl::InvalidArgumentError("viplan-blocks needs types block and column");
  }
  return std::make_shared<const ColumnsTask>(std::move(pddl));
}

OptionSchema ViplanHouseholdWorld::options() const {
  OptionSchema schema = PddlWorldOptions::Schema();
  schema.push_back(IntOption("seed", 0, 0, std::numeric_limits<int64_t>::max(),
                             "seed of the scene completion (where the unplaced objects go)"));
  return schema;
}

absl::string_view ViplanHouseholdWorld::BuiltinDomain() const {
  return viplan::ViplanHouseholdDomain();
}

absl::StatusOr<std::shared_ptr<const WorldTask>> ViplanHouseholdWorld::DoCompile(
    const TaskSpec& spec, const Options& options, const CompileBudget& budget) const {
  const std::string domain_text =
      spec.domain_pddl.empty() ? std::string(BuiltinDomain()) : spec.domain_pddl;
  SYM_ASSIGN_OR_RETURN(pddl::Domain domain, pddl::ParseDomain(domain_text, "domain"));
  SYM_ASSIGN_OR_RETURN(pddl::Problem problem,
                       pddl::ParseProblem(spec.problem_pddl, domain, "problem", budget.stop));
  const Vocabulary v = domain.vocabulary();
  for (const auto& [name, arity] : std::vector<std::pair<const char*, size_t>>{
           {"reachable", 1}, {"holding", 1}, {"open", 1}, {"inside", 2}, {"ontop", 2}}) {
    SYM_RETURN_IF_ERROR(NeedPredicate(v, "viplan-household", name, arity));
  }
  viplan::CompleteHouseholdInit(domain, static_cast<uint64_t>(options.Int("seed")), problem);
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const PddlTask> pddl,
                       PddlTask::FromParsed(std::move(domain), std::move(problem),
                                            PddlWorldOptions::From(options), budget));
  return std::make_shared<const HouseholdTask>(std::move(pddl));
}

std::vector<TaskSpec> ViplanBlocksExamples() {
  std::vector<TaskSpec> out;
  for (viplan::NamedProblem& p : viplan::ViplanBlocksSimpleProblems()) {
    out.push_back(TaskSpec{"viplan-blocks", std::string(viplan::ViplanBlocksDomain()),
                           std::move(p.pddl), ""});
  }
  return out;
}

std::vector<TaskSpec> ViplanHouseholdExamples() {
  std::vector<TaskSpec> out;
  for (viplan::NamedProblem& p : viplan::ViplanHouseholdSimpleProblems()) {
    out.push_back(TaskSpec{"viplan-household", std::string(viplan::ViplanHouseholdDomain()),
                           std::move(p.pddl), ""});
  }
  return out;
}

void RegisterViplanWorlds(WorldRegistry& registry) {
  registry.Register(WorldEntry{
      "viplan-blocks",
      "ViPlan Blocksworld: moveBlock between columns c1..c4, coloured blocks drawn in labelled "
      "columns, 600x400",
      [] { return std::make_unique<ViplanBlocksWorld>(); }, ViplanBlocksExamples});
  registry.Register(WorldEntry{
      "viplan-household",
      "ViPlan Household (iGibson ADL domain) with a seeded scene completion; text observations",
      [] { return std::make_unique<ViplanHouseholdWorld>(); }, ViplanHouseholdExamples});
}

}  // namespace symbolizer::sim

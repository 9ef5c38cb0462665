#include "sim/sprite/sprite_worlds.h"

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/image/image_codec.h"
#include "core/util/status_macros.h"
#include "sim/pddl/pddl_world.h"
#include "sim/pddl/scene_rules.h"
#include "sim/sprite/pddlgym_problems.h"
#include "sim/sprite/sprite_renderers.h"

namespace symbolizer::sim {
namespace {

const char* WorldName(SpriteKind kind) {
  switch (kind) {
    case SpriteKind::kBlocks:
      return "sprite-blocks";
    case SpriteKind::kHanoi:
      return "sprite-hanoi";
    case SpriteKind::kHanoiColor:
      return "sprite-hanoi-color";
  }
  return "sprite";
}

// The predicates (name, arity) the renderer reads; a user domain must declare them.
absl::Status CheckRenderable(SpriteKind kind, const Vocabulary& vocabulary) {
  std::vector<std::pair<const char*, size_t>> needed;
  if (kind == SpriteKind::kBlocks) {
    needed = {{"on", 2}, {"ontable", 1}, {"holding", 1}};
  } else {
    needed = {{"on", 2}, {"smaller", 2}};
  }
  for (const auto& [name, arity] : needed) {
    const PredicateDef* p = vocabulary.FindPredicate(name);
    if (p == nullptr || p->params.size() != arity) {
      return absl::InvalidArgumentError(
          absl::StrCat(WorldName(kind), " draws (", name, ") with ", arity,
                       " argument(s), but domain '", vocabulary.domain_name,
                       "' has no such predicate; use the built-in PDDLGym domain (empty domain) or "
                       "world 'pddl'"));
    }
  }
  return absl::OkStatus();
}

// The acceptance rule every scene world of the domain applies to the initial state (the Bullet
// worlds too), so that they accept the same problems and refuse the others alike.
absl::Status CheckScene(SpriteKind kind, const PddlTask& pddl) {
  const TaskInfo& info = pddl.info();
  if (kind == SpriteKind::kBlocks) {
    SYM_ASSIGN_OR_RETURN(BlocksRules rules, BlocksRules::For(pddl.domain(), info));
    return rules.Read(info.initial.bits).status();
  }
  SYM_ASSIGN_OR_RETURN(HanoiRules rules, HanoiRules::For(pddl.domain(), pddl.problem(), info));
  return rules.Read(info.initial.bits).status();
}

class SpriteTask final : public WrappedPddlTask {
 public:
  SpriteTask(SpriteKind kind, std::shared_ptr<const PddlTask> pddl)
      : WrappedPddlTask(std::move(pddl)), kind_(kind) {
    const pddl::Problem& problem = pddl_->problem();
    if (kind_ == SpriteKind::kBlocks) {
      blocks_ = sprite::MakeBlocksStyle(pddl_->info().vocabulary, problem.objects, problem.init);
    } else {
      hanoi_ =
          sprite::MakeHanoiStyle(problem.objects, problem.init, kind_ == SpriteKind::kHanoiColor);
    }
  }

  absl::StatusOr<Observation> Render(StateView state, const RenderOptions& options) const override {
    SYM_RETURN_IF_ERROR(pddl_->CheckState(state));
    SYM_ASSIGN_OR_RETURN(const image::ImageFormat format, image::ParseImageFormat(options.format));
    if (options.width < 0 || options.height < 0 || options.width > 8192 || options.height > 8192) {
      return absl::InvalidArgumentError("render size must be between 0 and 8192 pixels");
    }
    symbolizer::GroundTruth truth = Truth(state);
    cv::Mat image;
    if (kind_ == SpriteKind::kBlocks) {
      image = sprite::RenderBlocks(
          blocks_, truth.atoms,
          sprite::ResolveSize(options.width, options.height,
                              cv::Size(sprite::kBlocksWidth, sprite::kBlocksHeight)));
    } else {
      image = sprite::RenderHanoi(
          hanoi_, truth.atoms,
          sprite::ResolveSize(options.width, options.height,
                              cv::Size(sprite::kHanoiWidth, sprite::kHanoiHeight)));
    }
    Observation obs;
    SYM_ASSIGN_OR_RETURN(obs.image, image::EncodeImage(image, format));
    obs.mime_type = std::string(image::MimeType(format));
    obs.truth = std::move(truth);
    return obs;
  }

 private:
  SpriteKind kind_;
  sprite::BlocksStyle blocks_;
  sprite::HanoiStyle hanoi_;
};

TaskSpec Spec(SpriteKind kind, std::string problem) {
  TaskSpec spec;
  spec.world = WorldName(kind);
  spec.domain_pddl = std::string(kind == SpriteKind::kBlocks ? sprite::PddlgymBlocksDomain()
                                                             : sprite::PddlgymHanoiDomain());
  spec.problem_pddl = std::move(problem);
  return spec;
}

}  // namespace

absl::string_view SpriteWorld::BuiltinDomain() const {
  return kind_ == SpriteKind::kBlocks ? sprite::PddlgymBlocksDomain()
                                      : sprite::PddlgymHanoiDomain();
}

absl::StatusOr<std::shared_ptr<const WorldTask>> SpriteWorld::DoCompile(
    const TaskSpec& spec, const Options& options, const CompileBudget& budget) const {
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const PddlTask> pddl,
                       PddlTask::CompileWithBuiltinDomain(spec, BuiltinDomain(), options, budget));
  SYM_RETURN_IF_ERROR(CheckRenderable(kind_, pddl->info().vocabulary));
  SYM_RETURN_IF_ERROR(CheckScene(kind_, *pddl));
  return std::make_shared<const SpriteTask>(kind_, std::move(pddl));
}

std::vector<TaskSpec> SpriteWorldExamples(SpriteKind kind) {
  std::vector<TaskSpec> out;
  switch (kind) {
    case SpriteKind::kBlocks:
      // Colour-named blocks as in SYMBOLIZER's grounding sets, then PDDLGym-style letters.
      out.push_back(Spec(kind, sprite::BlocksProblem({"blue", "green", "red", "yellow"}, 1,
                                                     "sprite_blocks_colors_4")));
      out.push_back(
          Spec(kind, sprite::BlocksProblem(sprite::LetterNames(6), 7, "sprite_blocks_6")));
      break;
    case SpriteKind::kHanoi:
      out.push_back(Spec(kind, sprite::HanoiProblem({"peg1", "peg2", "peg3"}, {"d1", "d2", "d3"},
                                                    "sprite_hanoi_3")));
      out.push_back(Spec(kind, sprite::HanoiProblem({"peg1", "peg2", "peg3"},
                                                    {"d1", "d2", "d3", "d4"}, "sprite_hanoi_4")));
      break;
    case SpriteKind::kHanoiColor:
      out.push_back(Spec(kind, sprite::HanoiProblem({"left", "middle", "right"},
                                                    {"blue", "green", "red"}, "hanoi_color_3")));
      out.push_back(
          Spec(kind, sprite::HanoiProblem({"left", "middle", "right"},
                                          {"yellow", "blue", "green", "red"}, "hanoi_color_4")));
      break;
  }
  return out;
}

void RegisterSpriteWorlds(WorldRegistry& registry) {
  const std::pair<SpriteKind, const char*> worlds[] = {
      {SpriteKind::kBlocks,
       "PDDLGym Blocksworld (blocks.pddl) drawn as PDDLGym sprites, 480x480; blocks named by a "
       "colour are drawn in it"},
      {SpriteKind::kHanoi, "PDDLGym Towers of Hanoi (hanoi.pddl) as sprites, 630x225, red discs"},
      {SpriteKind::kHanoiColor,
       "Towers of Hanoi (hanoi.pddl) as sprites, 630x225, discs coloured by their names"},
  };
  for (const auto& [kind, description] : worlds) {
    registry.Register(WorldEntry{WorldName(kind), description,
                                 [kind = kind] { return std::make_unique<SpriteWorld>(kind); },
                                 [kind = kind] { return SpriteWorldExamples(kind); }});
  }
}

}  // namespace symbolizer::sim

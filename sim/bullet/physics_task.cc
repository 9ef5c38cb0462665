#include "sim/bullet/physics_task.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"
#include "sim/render/colors.h"

namespace symbolizer::sim::bullet {
namespace {

absl::StatusOr<render3d::Vec3> ParseVec3(const nlohmann::json& j, absl::string_view world,
                                         absl::string_view key) {
  const bool ok =
      j.is_array() && j.size() == 3 && std::all_of(j.begin(), j.end(), [](const nlohmann::json& v) {
        return v.is_number() && std::isfinite(v.get<float>()) && std::fabs(v.get<float>()) <= 1000;
      });
  if (!ok) {
    return absl::InvalidArgumentError(absl::StrCat(
        "world ", world, ": option camera.", key, " must be [x, y, z] with |x|, |y|, |z| <= 1000"));
  }
  return render3d::Vec3{j[0].get<float>(), j[1].get<float>(), j[2].get<float>()};
}

}  // namespace

render3d::Camera ViewOptions::Apply(render3d::Camera camera) const {
  if (eye) camera.eye = *eye;
  if (target) camera.target = *target;
  if (up) camera.up = *up;
  if (fov) camera.fov_y_deg = *fov;
  return camera;
}

OptionSchema ViewOptions::Schema() {
  const ViewOptions defaults;
  return {IntOption("width", defaults.width, 16, 4096, "default image width in pixels"),
          IntOption("height", defaults.height, 16, 4096, "default image height in pixels"),
          BoolOption("supersample", defaults.supersample, "2x2 anti-aliasing"),
          ObjectOption("camera",
                       "replaces the world's default framing; any of eye, target, up ([x, y, z], "
                       "metres) and fov (degrees in (1, 170))")};
}

absl::StatusOr<ViewOptions> ViewOptions::From(const Options& options, absl::string_view world) {
  ViewOptions view;
  view.width = static_cast<int>(options.Int("width"));
  view.height = static_cast<int>(options.Int("height"));
  view.supersample = options.Bool("supersample");
  if (!options.Given("camera")) return view;
  // The option reader checked that the camera is a JSON object; its keys are read here.
  const nlohmann::json camera = nlohmann::json::parse(options.String("camera"));
  for (const auto& [key, value] : camera.items()) {
    if (key == "eye") {
      SYM_ASSIGN_OR_RETURN(view.eye, ParseVec3(value, world, key));
    } else if (key == "target") {
      SYM_ASSIGN_OR_RETURN(view.target, ParseVec3(value, world, key));
    } else if (key == "up") {
      SYM_ASSIGN_OR_RETURN(view.up, ParseVec3(value, world, key));
    } else if (key == "fov") {
      if (!value.is_number() || !(value.get<float>() > 1) || !(value.get<float>() < 170)) {
        return absl::InvalidArgumentError(
            absl::StrCat("world ", world, ": option camera.fov must be degrees in (1, 170)"));
      }
      view.fov = value.get<float>();
    } else {
      return absl::InvalidArgumentError(absl::StrCat(
          "world ", world, ": option camera has no key '", key, "' (keys: eye, target, up, fov)"));
    }
  }
  return view;
}

absl::StatusOr<std::shared_ptr<const PddlTask>> CompileSymbolic(const TaskSpec& spec,
                                                                absl::string_view builtin_domain,
                                                                const CompileBudget& budget) {
  SYM_ASSIGN_OR_RETURN(
      pddl::Domain domain,
      pddl::ParseDomain(spec.domain_pddl.empty() ? builtin_domain : spec.domain_pddl, "domain"));
  SYM_ASSIGN_OR_RETURN(pddl::Problem problem,
                       pddl::ParseProblem(spec.problem_pddl, domain, "problem", budget.stop));
  SYM_ASSIGN_OR_RETURN(
      std::shared_ptr<const PddlTask> task,
      PddlTask::FromParsed(std::move(domain), std::move(problem), PddlWorldOptions{}, budget));
  // Building and settling the scene comes next: do not start it for a call that is over.
  SYM_RETURN_IF_ERROR(budget.stop.Check("compiling the physics scene"));
  return task;
}

render3d::Rgb ObjectColour(absl::string_view name, size_t index) {
  cv::Scalar bgr = render::ColorInName(name).value_or(render::Tab10(index));
  auto ch = [](double v) { return static_cast<uint8_t>(std::clamp(v, 0.0, 255.0)); };
  return render3d::Rgb{ch(bgr[2]), ch(bgr[1]), ch(bgr[0])};
}

absl::Status PhysicsTask::Init(std::shared_ptr<const PddlTask> symbolic, ViewOptions view,
                               const std::vector<int>& geometric_atoms) {
  symbolic_ = std::move(symbolic);
  view_ = view;
  info_ = symbolic_->info();
  geometric_mask_.assign(info_.words_per_state(), 0);
  for (int atom : geometric_atoms) {
    if (atom >= 0) geometric_mask_[atom >> 6] |= uint64_t{1} << (atom & 63);
  }
  // Atoms measured on the scene change with it, whatever the domain's actions say.
  auto geometric = [&](AtomId a) { return ((geometric_mask_[a >> 6] >> (a & 63)) & 1) != 0; };
  std::erase_if(info_.static_atoms, geometric);
  // The scene, not the domain's actions, says which of them hold.
  std::erase_if(info_.mutex_groups, [&](const std::vector<AtomId>& g) {
    return std::any_of(g.begin(), g.end(), geometric);
  });
  SYM_ASSIGN_OR_RETURN(Layout initial, CanonicalLayout(info_.initial.bits));
  // Settle the canonical layout so the initial state is a physical rest pose.
  {
    ScratchPool::Lease scratch = pool_.Get();
    std::string why;
    std::vector<int> below;
    for (const std::vector<int>& group : InitialSettleGroups(initial)) {
      if (!SettleOn(initial, group, below, *scratch, &why)) {
        return absl::InvalidArgumentError(absl::StrCat("initial scene is unstable: ", why));
      }
      below.insert(below.end(), group.begin(), group.end());
    }
  }
  info_.initial.snapshot = EncodeLayout(initial);
  absl::StatusOr<std::vector<uint64_t>> back = ReadBack(initial, info_.initial.bits);
  if (!back.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("initial scene cannot be realised: ", back.status().message()));
  }
  if (*back != info_.initial.bits) {
    return absl::InvalidArgumentError(
        "initial scene cannot be realised: the atoms measured on its layout differ from the "
        "initial atoms");
  }
  return absl::OkStatus();
}

int PhysicsTask::AtomIdOf(absl::string_view predicate, std::vector<std::string> args) const {
  std::optional<AtomId> id = info_.FindAtom(Atom{std::string(predicate), std::move(args), false});
  return id ? static_cast<int>(*id) : -1;
}

absl::StatusOr<std::vector<uint64_t>> PhysicsTask::ReadBack(const Layout& layout,
                                                            absl::Span<const uint64_t> base) const {
  std::vector<uint64_t> bits(base.begin(), base.end());
  for (size_t w = 0; w < bits.size(); ++w) bits[w] &= ~geometric_mask_[w];
  SYM_RETURN_IF_ERROR(ReadGeometry(layout, bits));
  return bits;
}

absl::StatusOr<Layout> PhysicsTask::LayoutOf(StateView state) const {
  SYM_RETURN_IF_ERROR(symbolic_->CheckState(state));
  if (state.snapshot.empty()) return CanonicalLayout(state.bits);
  SYM_ASSIGN_OR_RETURN(Layout layout, DecodeLayout(state.snapshot, NumBodies()));
  absl::StatusOr<std::vector<uint64_t>> back = ReadBack(layout, state.bits);
  if (!back.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("state snapshot is not a valid scene: ", back.status().message()));
  }
  if (!std::equal(back->begin(), back->end(), state.bits.begin())) {
    return absl::InvalidArgumentError("state snapshot disagrees with the state's atoms");
  }
  return layout;
}

std::vector<std::vector<int>> PhysicsTask::InitialSettleGroups(const Layout& layout) const {
  std::vector<int> all;
  for (int b = 0; b < static_cast<int>(layout.poses.size()); ++b) {
    if (b != layout.held) all.push_back(b);
  }
  return {all};
}

std::vector<std::vector<int>> PhysicsTask::GroupsByLevel(const Layout& layout, float level_height) {
  std::vector<std::vector<int>> groups;
  for (int b = 0; b < static_cast<int>(layout.poses.size()); ++b) {
    if (b == layout.held) continue;
    const size_t level = static_cast<size_t>(
        std::max(0L, std::lround(layout.poses[b].position[2] / level_height - 0.5f)));
    if (groups.size() <= level) groups.resize(level + 1);
    groups[level].push_back(b);
  }
  return groups;
}

bool PhysicsTask::SettleOn(Layout& layout, const std::vector<int>& moving,
                           const std::vector<int>& resting, Scratch& scratch,
                           std::string* why) const {
  if (moving.empty()) return true;
  std::vector<SimBody> bodies = statics_;
  for (int b : resting) bodies.push_back(SimBody{SpecOf(b), layout.poses[b], /*fixed=*/true});
  for (int b : moving) bodies.push_back(SimBody{SpecOf(b), layout.poses[b]});
  std::optional<std::vector<BodyPose>> settled = SettleStable(scratch, bodies, why);
  if (!settled) return false;
  const size_t first = statics_.size() + resting.size();
  for (size_t k = 0; k < moving.size(); ++k) layout.poses[moving[k]] = (*settled)[first + k];
  return true;
}

std::vector<SimBody> PhysicsTask::Bodies(const Layout& layout,
                                         const std::vector<int>& which) const {
  std::vector<SimBody> bodies = statics_;
  for (int b : which) bodies.push_back(SimBody{SpecOf(b), layout.poses[b]});
  return bodies;
}

void PhysicsTask::Place(const std::vector<int>& which, const std::vector<BodyPose>& settled,
                        Layout& layout) const {
  for (size_t k = 0; k < which.size(); ++k) layout.poses[which[k]] = settled[statics_.size() + k];
}

std::optional<std::vector<BodyPose>> PhysicsTask::SettleStable(Scratch& scratch,
                                                               const std::vector<SimBody>& bodies,
                                                               std::string* why) const {
  if (bodies.empty()) return std::vector<BodyPose>();
  SettleResult r = scratch.Settle(bodies, settle_);
  if (!r.at_rest) {
    *why = absl::StrCat("bodies still moving after ", r.steps, " settle steps");
    return std::nullopt;
  }
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (!bodies[i].dynamic()) continue;
    float d2 = 0;
    for (int k = 0; k < 3; ++k) {
      float d = r.poses[i].position[k] - bodies[i].pose.position[k];
      d2 += d * d;
    }
    if (std::sqrt(d2) > limits_.max_displacement) {
      *why = absl::StrCat("body moved ", std::sqrt(d2) * 1000, " mm while settling (limit ",
                          limits_.max_displacement * 1000, " mm)");
      return std::nullopt;
    }
    if (r.poses[i].TiltDegrees() > limits_.max_tilt_deg) {
      *why = absl::StrCat("body tilted ", r.poses[i].TiltDegrees(), " degrees (limit ",
                          limits_.max_tilt_deg, ")");
      return std::nullopt;
    }
  }
  return std::move(r.poses);
}

absl::StatusOr<Trial> PhysicsTask::Try(StateView state, ActionId action) const {
  if (action >= info_.actions.size()) {
    return absl::InvalidArgumentError(absl::StrCat("action id ", action, " is outside the ",
                                                   info_.actions.size(), "-action space"));
  }
  SYM_ASSIGN_OR_RETURN(Layout layout, LayoutOf(state));
  Trial trial;
  if (!symbolic_->Applicable(state, action)) {
    trial.outcome = Outcome::kNotApplicable;
    trial.detail = symbolic_->grounded().DescribeUnmet(state.bits, action);
    return trial;
  }
  std::vector<uint64_t> predicted(info_.words_per_state());
  symbolic_->grounded().Apply(state.bits, action, predicted.data());
  std::optional<Layout> next;
  {
    ScratchPool::Lease scratch = pool_.Get();
    next = Simulate(layout, state.bits, action, *scratch, &trial.detail);
  }
  if (!next) {
    trial.outcome = Outcome::kUnstable;
    return trial;
  }
  trial.layout = std::move(*next);
  absl::StatusOr<std::vector<uint64_t>> back = ReadBack(trial.layout, predicted);
  if (!back.ok()) {
    trial.outcome = Outcome::kMismatch;
    trial.detail = std::string(back.status().message());
    return trial;
  }
  trial.bits = *std::move(back);
  trial.outcome = trial.bits == predicted ? Outcome::kApplied : Outcome::kMismatch;
  if (trial.outcome == Outcome::kMismatch) trial.detail = "measured atoms differ from PDDL's";
  return trial;
}

absl::Status PhysicsTask::Expand(absl::Span<const StateView> states, ExpandResult& out) const {
  const size_t words = info_.words_per_state();
  out.Clear(words);
  std::vector<Layout> layouts;
  layouts.reserve(states.size());
  for (const StateView& s : states) {
    SYM_ASSIGN_OR_RETURN(Layout l, LayoutOf(s));
    layouts.push_back(std::move(l));
  }
  ScratchPool::Lease scratch = pool_.Get();
  std::vector<uint64_t> predicted(words);
  std::string why;
  for (size_t i = 0; i < states.size(); ++i) {
    for (ActionId a : symbolic_->ApplicableActions(states[i])) {
      symbolic_->grounded().Apply(states[i].bits, a, predicted.data());
      std::optional<Layout> next = Simulate(layouts[i], states[i].bits, a, *scratch, &why);
      if (!next) continue;
      absl::StatusOr<std::vector<uint64_t>> back = ReadBack(*next, predicted);
      if (!back.ok() || *back != predicted) continue;  // physically failed: not applicable
      std::string snapshot = EncodeLayout(*next);
      SYM_RETURN_IF_ERROR(out.Reserve(1, snapshot.size()));
      out.Add(a, predicted, std::move(snapshot));
    }
    out.EndParent();
  }
  return absl::OkStatus();
}

absl::StatusOr<std::optional<State>> PhysicsTask::Step(StateView state, ActionId action) const {
  SYM_ASSIGN_OR_RETURN(Trial trial, Try(state, action));
  if (trial.outcome != Outcome::kApplied) return std::optional<State>();
  return std::optional<State>(State(std::move(trial.bits), EncodeLayout(trial.layout)));
}

std::vector<Atom> PhysicsTask::GroundTruth(StateView state) const {
  absl::StatusOr<Layout> layout = LayoutOf(state);
  if (layout.ok()) {
    absl::StatusOr<std::vector<uint64_t>> bits = ReadBack(*layout, state.bits);
    if (bits.ok()) return info_.AtomsOf(StateView{*bits, {}});
  }
  return info_.AtomsOf(state);
}

absl::StatusOr<render3d::Image> PhysicsTask::RenderImage(StateView state, int width,
                                                         int height) const {
  SYM_ASSIGN_OR_RETURN(Layout layout, LayoutOf(state));
  std::vector<render3d::Instance> scene;
  BuildScene(layout, scene);
  render3d::RenderSettings settings;
  // One dimension given: the other follows the configured aspect ratio.
  settings.width = width > 0    ? width
                   : height > 0 ? std::max(1, height * view_.width / view_.height)
                                : view_.width;
  settings.height = height > 0  ? height
                    : width > 0 ? std::max(1, width * view_.height / view_.width)
                                : view_.height;
  settings.supersample = view_.supersample;
  return render3d::Render(scene, view_.Apply(DefaultCamera()), settings);
}

absl::StatusOr<Observation> PhysicsTask::Render(StateView state,
                                                const RenderOptions& options) const {
  SYM_ASSIGN_OR_RETURN(render3d::Image image, RenderImage(state, options.width, options.height));
  SYM_ASSIGN_OR_RETURN(render3d::EncodedImage encoded, render3d::Encode(image, options.format));
  Observation obs;
  obs.image = std::move(encoded.bytes);
  obs.mime_type = std::move(encoded.mime_type);
  symbolizer::GroundTruth truth;
  truth.objects = info_.objects;
  truth.atoms = GroundTruth(state);
  truth.goal = info_.GoalAtoms();
  obs.truth = std::move(truth);
  return obs;
}

}  // namespace symbolizer::sim::bullet

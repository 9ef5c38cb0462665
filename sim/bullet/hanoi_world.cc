// bullet-hanoi: disks as tilt-locked cylinders (free cylinders rock and flip, SIM.md §4.4) on
// visual-only pegs; a move drops the disk 1 mm above its target on the target peg's axis.
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "btBulletDynamicsCommon.h"
#include "core/pddl/sexpr.h"
#include "core/util/status_macros.h"
#include "sim/bullet/bullet_worlds.h"
#include "sim/pddl/scene_rules.h"
#include "sim/sym_sim_data.h"

namespace symbolizer::sim::bullet {

namespace {

bool HasMoveLiterals(absl::string_view problem) {
  absl::StatusOr<pddl::SExpr> e = pddl::ReadSExpr(problem, "problem");
  if (!e.ok()) return false;
  for (const pddl::SExpr& section : e->items) {
    if (!section.HeadIs(":init")) continue;
    for (const pddl::SExpr& atom : section.items) {
      if (atom.HeadIs("move")) return true;
    }
  }
  return false;
}

constexpr float kHalfThick = 0.01f;  // 2 cm disks
constexpr float kMinRadius = 0.02f;
constexpr float kRadiusStep = 0.008f;
constexpr float kDropGap = 0.001f;
constexpr float kEps = 0.003f;       // read-back height tolerance
constexpr float kAxisTol = 0.005f;   // read-back: disk centre to peg axis
constexpr float kTiltLimit = 10.0f;  // degrees
constexpr size_t kMaxDisks = 24;     // the largest disk's radius is then 20.4 cm

class HanoiTask final : public PhysicsTask {
 public:
  // `options` read against BulletHanoiOptions().
  static absl::StatusOr<std::shared_ptr<const PhysicsTask>> Create(const TaskSpec& spec,
                                                                   const Options& options,
                                                                   const CompileBudget& budget) {
    SYM_ASSIGN_OR_RETURN(ViewOptions view, ViewOptions::From(options, "bullet-hanoi"));
    // PDDLGym's hanoi.pddl (the same dynamics, plus "action literals" (move ?disc ?to) in :init
    // that gate every move) when the problem lists such literals.
    SYM_ASSIGN_OR_RETURN(std::shared_ptr<const PddlTask> symbolic,
                         CompileSymbolic(spec,
                                         HasMoveLiterals(spec.problem_pddl)
                                             ? data::EmbeddedFile("pddlgym/hanoi.pddl")
                                             : HanoiDomain(),
                                         budget));
    auto task = std::shared_ptr<HanoiTask>(new HanoiTask());
    task->settle_.max_steps = static_cast<int>(options.Int("max_settle_steps"));
    SYM_RETURN_IF_ERROR(task->Setup(std::move(symbolic), view));
    return std::shared_ptr<const PhysicsTask>(std::move(task));
  }

 protected:
  size_t NumBodies() const override { return disks_.size(); }
  const BodySpec* SpecOf(int body) const override { return &specs_[body]; }

  std::optional<Layout> Simulate(const Layout& parent, absl::Span<const uint64_t> /*parent_bits*/,
                                 ActionId action, Scratch& scratch,
                                 std::string* why) const override {
    const Move& m = moves_[action];
    Layout next = parent;
    BodyPose p;
    std::vector<int> support;
    if (m.to_disk >= 0) {
      const BodyPose& below = parent.poses[m.to_disk];
      p.position = {below.position[0], below.position[1],
                    below.position[2] + 2 * kHalfThick + kDropGap};
      support = {m.to_disk};
    } else {
      p.position = {PegX(m.to_peg), 0, kHalfThick + kDropGap};
    }
    next.poses[m.disk] = p;
    // The source stack only loses its top disk: bodies at rest under a load stay at rest when
    // it is lifted. The disk settles on the target's top disk, held in place: tilt-locked disks
    // cannot tip, so the stack under it bears any load centred on the peg. Disks on other pegs
    // are out of reach (pegs stand 4 cm further apart than the largest disk is wide).
    if (!SettleOn(next, {m.disk}, support, scratch, why)) return std::nullopt;
    return next;
  }

  std::vector<std::vector<int>> InitialSettleGroups(const Layout& layout) const override {
    return GroupsByLevel(layout, 2 * kHalfThick);
  }

  absl::Status ReadGeometry(const Layout& layout, std::vector<uint64_t>& bits) const override {
    const int nd = disks_.size();
    std::vector<bool> covered(objects_.size(), false);
    std::vector<int> peg_of(nd, -1);
    for (int d = 0; d < nd; ++d) {
      const BodyPose& p = layout.poses[d];
      if (p.TiltDegrees() > kTiltLimit) {
        return absl::InvalidArgumentError(
            absl::StrCat("disk ", disks_[d], " is tilted ", p.TiltDegrees(), " degrees"));
      }
      for (int g = 0; g < static_cast<int>(pegs_.size()); ++g) {
        if (std::hypot(p.position[0] - PegX(g), p.position[1]) <= kAxisTol) peg_of[d] = g;
      }
      if (peg_of[d] < 0) {
        return absl::InvalidArgumentError(absl::StrCat("disk ", disks_[d], " is on no peg"));
      }
    }
    for (int d = 0; d < nd; ++d) {
      const BodyPose& p = layout.poses[d];
      float bottom = p.position[2] - kHalfThick;
      int support = -1;  // object index
      if (std::fabs(bottom) <= kEps) {
        support = peg_object_[peg_of[d]];
      } else {
        for (int e = 0; e < nd; ++e) {
          if (e == d || peg_of[e] != peg_of[d]) continue;
          if (std::fabs(bottom - (layout.poses[e].position[2] + kHalfThick)) > kEps) continue;
          if (support >= 0) {
            return absl::InvalidArgumentError(
                absl::StrCat("disk ", disks_[d], " rests on two disks"));
          }
          support = disk_object_[e];
        }
      }
      if (support < 0) {
        return absl::InvalidArgumentError(absl::StrCat("disk ", disks_[d], " is floating"));
      }
      if (covered[support]) {
        return absl::InvalidArgumentError(absl::StrCat("two disks rest on ", objects_[support]));
      }
      covered[support] = true;
      int atom = rules_.on(d, support);
      if (atom < 0) {
        return absl::InvalidArgumentError(absl::StrCat("the geometry shows (on ", disks_[d], " ",
                                                       objects_[support],
                                                       "), which is outside the atom space"));
      }
      SetBit(bits, atom);
    }
    for (size_t o = 0; o < objects_.size(); ++o) {
      if (covered[o]) continue;
      if (rules_.clear(o) < 0 && rules_.has_clear()) {
        return absl::InvalidArgumentError(absl::StrCat("the geometry shows (clear ", objects_[o],
                                                       "), which is outside the atom space"));
      }
      SetBit(bits, rules_.clear(o));
    }
    return absl::OkStatus();
  }

  absl::StatusOr<Layout> CanonicalLayout(absl::Span<const uint64_t> bits) const override {
    SYM_ASSIGN_OR_RETURN(HanoiRules::Scene scene, rules_.Read(bits));
    const int nd = disks_.size();
    const std::vector<int>& above = scene.above;
    Layout layout;
    layout.poses.resize(nd);
    for (size_t g = 0; g < pegs_.size(); ++g) {
      int level = 0;
      for (int d = above[peg_object_[g]]; d >= 0; d = above[disk_object_[d]], ++level) {
        if (level > nd) break;
        layout.poses[d].position = {PegX(g), 0, kHalfThick + 2 * kHalfThick * level};
      }
    }
    return layout;
  }

  void BuildScene(const Layout& layout, std::vector<render3d::Instance>& scene) const override {
    scene.push_back({&base_mesh_, {{0, 0, -0.01f}, {0, 0, 0, 1}}, {150, 110, 70}});
    for (size_t g = 0; g < pegs_.size(); ++g) {
      scene.push_back({&peg_mesh_, {{PegX(g), 0, peg_half_height_}, {0, 0, 0, 1}}, {120, 85, 50}});
    }
    for (size_t d = 0; d < disks_.size(); ++d) {
      const BodyPose& p = layout.poses[d];
      scene.push_back({&disk_meshes_[d],
                       {{p.position[0], p.position[1], p.position[2]},
                        {p.rotation[0], p.rotation[1], p.rotation[2], p.rotation[3]}},
                       colours_[d]});
    }
  }

  render3d::Camera DefaultCamera() const override {
    const float half_width = PegX(pegs_.size() - 1) + peg_spacing_ * 0.5f;
    const float d = std::max(0.4f, 3.0f * half_width);
    render3d::Camera c;
    c.target = {0, 0, peg_half_height_ * 0.8f};
    c.eye = {0, -d * 0.9f, peg_half_height_ + d * 0.45f};
    c.fov_y_deg = 40;
    return c;
  }

 private:
  struct Move {
    int disk = -1;
    int from_disk = -1;  // disk index, or -1 when `from` is a peg
    int to_disk = -1;
    int to_peg = -1;
  };

  HanoiTask() = default;

  absl::Status Setup(std::shared_ptr<const PddlTask> symbolic, const ViewOptions& view) {
    const TaskInfo& info = symbolic->info();
    SYM_ASSIGN_OR_RETURN(rules_, HanoiRules::For(symbolic->domain(), symbolic->problem(), info));
    objects_ = rules_.objects();
    disk_object_ = rules_.disk_objects();
    peg_object_ = rules_.peg_objects();
    const int no = objects_.size(), nd = disk_object_.size();
    if (disk_object_.size() > kMaxDisks) {
      return absl::InvalidArgumentError(
          absl::StrCat("bullet-hanoi: at most ", kMaxDisks, " disks"));
    }
    auto index = [&](const std::string& name) {
      return static_cast<int>(std::find(objects_.begin(), objects_.end(), name) - objects_.begin());
    };
    for (int o = 0; o < no; ++o) disk_of_object_.push_back(rules_.disk_of(o));
    for (int d = 0; d < nd; ++d) {
      disks_.push_back(objects_[disk_object_[d]]);
      rank_.push_back(rules_.rank(d));
    }
    for (int o : peg_object_) pegs_.push_back(objects_[o]);
    float max_radius = kMinRadius + kRadiusStep * (nd - 1);
    peg_spacing_ = 2 * max_radius + 0.04f;
    peg_half_height_ = (nd + 1) * kHalfThick + 0.02f;
    shapes_.reserve(nd);
    specs_.resize(nd);
    for (int d = 0; d < nd; ++d) {
      float r = kMinRadius + kRadiusStep * rank_[d];
      shapes_.push_back(std::make_unique<btCylinderShapeZ>(btVector3(r, r, kHalfThick)));
      specs_[d].shape = shapes_.back().get();
      specs_[d].mass = 0.05f + 0.02f * rank_[d];
      specs_[d].tilt_locked = true;
      disk_meshes_.push_back(render3d::MakeCylinder(r, kHalfThick, 32));
      colours_.push_back(ObjectColour(disks_[d], rank_[d]));
    }
    peg_mesh_ = render3d::MakeCylinder(0.006f, peg_half_height_, 12);
    base_mesh_ = render3d::MakeBox(
        {PegX(pegs_.size() - 1) + peg_spacing_ * 0.5f, max_radius + 0.03f, 0.01f});
    for (const GroundAction& a : info.actions) {
      if (a.name != "move" || a.args.size() != 3) {
        return absl::InvalidArgumentError(absl::StrCat(
            "bullet-hanoi has no skill for action ", a.ToString(), " (known: move disc from to)"));
      }
      Move m;
      int d = index(a.args[0]), from = index(a.args[1]), to = index(a.args[2]);
      if (d >= no || disk_of_object_[d] < 0 || from >= no || to >= no) {
        return absl::InvalidArgumentError(
            absl::StrCat("bullet-hanoi: action ", a.ToString(), " does not move a disk"));
      }
      m.disk = disk_of_object_[d];
      m.from_disk = disk_of_object_[from];
      m.to_disk = disk_of_object_[to];
      if (m.to_disk < 0) {
        m.to_peg = std::find(peg_object_.begin(), peg_object_.end(), to) - peg_object_.begin();
      }
      moves_.push_back(m);
    }
    return Init(std::move(symbolic), view, rules_.SceneAtoms());
  }

  float PegX(size_t g) const {
    return (static_cast<float>(g) - (static_cast<float>(pegs_.size()) - 1) * 0.5f) * peg_spacing_;
  }

  std::vector<std::string> objects_, disks_, pegs_;
  std::vector<int> disk_object_, peg_object_, disk_of_object_, rank_;
  std::vector<Move> moves_;
  std::vector<std::unique_ptr<btCylinderShapeZ>> shapes_;
  std::vector<BodySpec> specs_;
  std::vector<render3d::Mesh> disk_meshes_;
  std::vector<render3d::Rgb> colours_;
  render3d::Mesh peg_mesh_, base_mesh_;
  HanoiRules rules_;  // the scene's atoms and the acceptance rule (sim/pddl/scene_rules.h)
  float peg_spacing_ = 0.2f;
  float peg_half_height_ = 0.1f;
};

}  // namespace

absl::StatusOr<std::shared_ptr<const PhysicsTask>> CompileBulletHanoi(const TaskSpec& spec,
                                                                      const Options& options,
                                                                      const CompileBudget& budget) {
  return HanoiTask::Create(spec, options, budget);
}

}  // namespace symbolizer::sim::bullet

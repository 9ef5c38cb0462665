// bullet-blocks: 5 cm cubes on a table, a table-slot grid for put-down, stacks centred on their
// support (plus an optional "sloppy gripper" offset), physics settles every placement.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "btBulletDynamicsCommon.h"
#include "core/util/status_macros.h"
#include "sim/bullet/bullet_worlds.h"
#include "sim/pddl/scene_rules.h"

namespace symbolizer::sim::bullet {

namespace {

constexpr float kHalf = 0.025f;      // 5 cm cubes
constexpr float kSpacing = 0.08f;    // table slot pitch
constexpr float kDropGap = 0.001f;   // placements start 1 mm above their support
constexpr float kEps = 0.003f;       // read-back height tolerance
constexpr float kTiltLimit = 10.0f;  // read-back tilt limit, degrees

enum class Skill { kPickUp, kPutDown, kStack, kUnstack };

struct SkillCall {
  Skill skill;
  int x = -1;
  int y = -1;
};

struct Point2 {
  float x, y;
};

float Cross(Point2 o, Point2 a, Point2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// The overlap of two convex counter-clockwise polygons (Sutherland-Hodgman: clip `subject` by
// every edge of `clip`); empty when they do not overlap.
std::vector<Point2> ClipConvex(std::vector<Point2> subject, const std::vector<Point2>& clip) {
  for (size_t e = 0; e < clip.size() && !subject.empty(); ++e) {
    const Point2 a = clip[e], b = clip[(e + 1) % clip.size()];
    std::vector<Point2> kept;
    for (size_t i = 0; i < subject.size(); ++i) {
      const Point2 p = subject[i], q = subject[(i + 1) % subject.size()];
      const float dp = Cross(a, b, p), dq = Cross(a, b, q);
      if (dp >= 0) kept.push_back(p);
      if ((dp >= 0) != (dq >= 0)) {
        const float t = dp / (dp - dq);
        kept.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
      }
    }
    subject = std::move(kept);
  }
  return subject;
}

// How far `p` lies inside a convex counter-clockwise polygon (negative outside; -1 m for an
// empty polygon).
float InsideDistance(const std::vector<Point2>& polygon, Point2 p) {
  if (polygon.size() < 3) return -1;
  float inside = std::numeric_limits<float>::max();
  for (size_t e = 0; e < polygon.size(); ++e) {
    const Point2 a = polygon[e], b = polygon[(e + 1) % polygon.size()];
    const float length = std::hypot(b.x - a.x, b.y - a.y);
    if (length > 0) inside = std::min(inside, Cross(a, b, p) / length);
  }
  return inside;
}

// True when the problem's :objects declare something of type robot.
bool DeclaresRobot(absl::string_view problem) {
  absl::StatusOr<pddl::SExpr> e = pddl::ReadSExpr(problem, "problem");
  if (!e.ok()) return false;
  for (const pddl::SExpr& section : e->items) {
    if (!section.HeadIs(":objects")) continue;
    for (size_t i = 1; i + 1 < section.items.size(); ++i) {
      if (section.items[i].IsWord("-") && section.items[i + 1].IsWord("robot")) return true;
    }
  }
  return false;
}

class BlocksTask final : public PhysicsTask {
 public:
  // `options` read against BulletBlocksOptions().
  static absl::StatusOr<std::shared_ptr<const PhysicsTask>> Create(const TaskSpec& spec,
                                                                   const Options& options,
                                                                   const CompileBudget& budget) {
    SYM_ASSIGN_OR_RETURN(ViewOptions view, ViewOptions::From(options, "bullet-blocks"));
    SYM_ASSIGN_OR_RETURN(
        std::shared_ptr<const PddlTask> symbolic,
        CompileSymbolic(
            spec, DeclaresRobot(spec.problem_pddl) ? BlocksRobotDomain() : BlocksDomain(), budget));
    auto task = std::shared_ptr<BlocksTask>(new BlocksTask());
    task->place_offset_ = static_cast<float>(options.Double("place_offset"));
    task->settle_.max_steps = static_cast<int>(options.Int("max_settle_steps"));
    SYM_RETURN_IF_ERROR(task->Setup(std::move(symbolic), view));
    if (const std::string& knocked = options.String("knock_block"); !knocked.empty()) {
      const double heading = options.Double("knock_heading_deg") * M_PI / 180;
      const double speed = options.Double("knock_speed");
      SYM_RETURN_IF_ERROR(
          task->KnockInitial(knocked, {static_cast<float>(speed * std::cos(heading)),
                                       static_cast<float>(speed * std::sin(heading)), 0.0f}));
    }
    return std::shared_ptr<const PhysicsTask>(std::move(task));
  }

 protected:
  size_t NumBodies() const override { return blocks_.size(); }
  const BodySpec* SpecOf(int) const override { return &spec_; }

  std::optional<Layout> Simulate(const Layout& parent, absl::Span<const uint64_t> parent_bits,
                                 ActionId action, Scratch& scratch,
                                 std::string* why) const override {
    const SkillCall& call = skills_[action];
    Layout next = parent;
    switch (call.skill) {
      case Skill::kPickUp:
      case Skill::kUnstack:
        next.held = call.x;
        next.poses[call.x] = BodyPose{};
        // Lifting the top block cannot destabilise the blocks under it (they were at rest under
        // a larger load): nothing to simulate.
        break;
      case Skill::kPutDown: {
        next.held = -1;
        std::optional<int> slot = FreeSlot(parent);
        if (!slot) {
          *why = "no free table slot";
          return std::nullopt;
        }
        next.poses[call.x] = BodyPose{};
        next.poses[call.x].position = {SlotX(*slot), 0, kHalf + kDropGap};
        if (!SettleOn(next, {call.x}, WithinReach(next, call.x), scratch, why)) return std::nullopt;
        break;
      }
      case Skill::kStack: {
        next.held = -1;
        const BodyPose& below = parent.poses[call.y];
        float yaw = below.Yaw();
        BodyPose p;
        p.position = {below.position[0] + place_offset_ * std::cos(yaw),
                      below.position[1] + place_offset_ * std::sin(yaw),
                      below.position[2] + 2 * kHalf + kDropGap};
        auto q = render3d::YawQuaternion(yaw);
        p.rotation = {q[0], q[1], q[2], q[3]};
        next.poses[call.x] = p.Quantised();
        // The placed block settles on the blocks it can touch, held in place; the tower under
        // it must then bear the new load (rigid-body statics, see Balanced).
        if (!SettleOn(next, {call.x}, WithinReach(next, call.x), scratch, why)) return std::nullopt;
        std::vector<int> tower = Chain(call.y, parent_bits);
        tower.push_back(call.x);
        if (!Balanced(next, tower, why)) return std::nullopt;
        break;
      }
    }
    return next;
  }

  std::vector<std::vector<int>> InitialSettleGroups(const Layout& layout) const override {
    return GroupsByLevel(layout, 2 * kHalf);
  }

  absl::Status ReadGeometry(const Layout& layout, std::vector<uint64_t>& bits) const override {
    const int n = blocks_.size();
    std::vector<int> support(n, -2);  // -1 table, -2 held
    std::vector<int> above(n, -1);
    for (int i = 0; i < n; ++i) {
      if (i == layout.held) continue;
      const BodyPose& p = layout.poses[i];
      if (p.TiltDegrees() > kTiltLimit) {
        return absl::InvalidArgumentError(
            absl::StrCat("block ", blocks_[i], " is tilted ", p.TiltDegrees(), " degrees"));
      }
      float bottom = p.position[2] - kHalf;
      if (std::fabs(bottom) <= kEps) {
        support[i] = -1;
        continue;
      }
      int found = -1;
      for (int j = 0; j < n; ++j) {
        if (j == i || j == layout.held) continue;
        const BodyPose& q = layout.poses[j];
        if (std::fabs(bottom - (q.position[2] + kHalf)) > kEps) continue;
        // The centre of i must lie over j's top face (in j's frame).
        float yaw = q.Yaw(), dx = p.position[0] - q.position[0], dy = p.position[1] - q.position[1];
        float lx = std::cos(yaw) * dx + std::sin(yaw) * dy;
        float ly = -std::sin(yaw) * dx + std::cos(yaw) * dy;
        if (std::fabs(lx) > kHalf || std::fabs(ly) > kHalf) continue;
        if (found >= 0) {
          return absl::InvalidArgumentError(absl::StrCat("block ", blocks_[i], " rests on both ",
                                                         blocks_[found], " and ", blocks_[j]));
        }
        found = j;
      }
      if (found < 0) {
        return absl::InvalidArgumentError(
            absl::StrCat("block ", blocks_[i], " is neither on the table nor on a block"));
      }
      if (above[found] >= 0) {
        return absl::InvalidArgumentError(absl::StrCat("blocks ", blocks_[above[found]], " and ",
                                                       blocks_[i], " both rest on ",
                                                       blocks_[found]));
      }
      support[i] = found;
      above[found] = i;
    }
    auto set = [&](int atom, absl::string_view what) -> absl::Status {
      if (atom < 0) {
        return absl::InvalidArgumentError(
            absl::StrCat("the geometry shows ", what, ", which is outside the atom space"));
      }
      SetBit(bits, atom);
      return absl::OkStatus();
    };
    for (int i = 0; i < n; ++i) {
      if (support[i] >= 0) {
        SYM_RETURN_IF_ERROR(set(rules_.on(i, support[i]),
                                absl::StrCat("(on ", blocks_[i], " ", blocks_[support[i]], ")")));
      } else if (support[i] == -1) {
        SYM_RETURN_IF_ERROR(set(rules_.ontable(i), absl::StrCat("(ontable ", blocks_[i], ")")));
      }
      if (i == layout.held) {
        SYM_RETURN_IF_ERROR(set(rules_.holding(i), absl::StrCat("(holding ", blocks_[i], ")")));
      } else if (above[i] < 0 && rules_.has_clear()) {
        SYM_RETURN_IF_ERROR(set(rules_.clear(i), absl::StrCat("(clear ", blocks_[i], ")")));
      }
    }
    const std::vector<int>& hand = layout.held < 0 ? rules_.handempty() : rules_.handfull();
    if (hand.empty() && (layout.held < 0 ? rules_.has_handempty() : rules_.has_handfull())) {
      return absl::InvalidArgumentError(absl::StrCat("the geometry shows (",
                                                     layout.held < 0 ? "handempty" : "handfull",
                                                     "), which is outside the atom space"));
    }
    for (int a : hand) SetBit(bits, a);
    return absl::OkStatus();
  }

  absl::StatusOr<Layout> CanonicalLayout(absl::Span<const uint64_t> bits) const override {
    SYM_ASSIGN_OR_RETURN(BlocksRules::Scene scene, rules_.Read(bits));
    const int n = blocks_.size();
    Layout layout;
    layout.poses.resize(n);
    layout.held = scene.held;
    const std::vector<int>& above = scene.above;
    // Towers in slots, in object order of their bottom block.
    int slot = 0;
    for (int i = 0; i < n; ++i) {
      if (scene.below[i] >= 0 || i == layout.held) continue;
      int level = 0;
      for (int b = i; b >= 0; b = above[b], ++level) {
        layout.poses[b].position = {SlotX(slot), 0, kHalf + 2 * kHalf * level};
      }
      ++slot;
    }
    return layout;
  }

  void BuildScene(const Layout& layout, std::vector<render3d::Instance>& scene) const override {
    scene.push_back({&table_mesh_, {{0, 0, -0.01f}, {0, 0, 0, 1}}, {176, 134, 90}});
    float top = 0;
    for (size_t i = 0; i < blocks_.size(); ++i) {
      if (static_cast<int>(i) == layout.held) continue;
      const BodyPose& p = layout.poses[i];
      top = std::max(top, p.position[2] + kHalf);
      scene.push_back({&block_mesh_,
                       {{p.position[0], p.position[1], p.position[2]},
                        {p.rotation[0], p.rotation[1], p.rotation[2], p.rotation[3]}},
                       colours_[i]});
    }
    // The gripper hovers above the tallest tower, carrying the held block.
    float gz = std::max(top, 2 * kHalf) + 0.12f;
    scene.push_back({&gripper_mesh_, {{0, 0, gz + 0.015f}, {0, 0, 0, 1}}, {90, 90, 95}});
    if (layout.held >= 0) {
      scene.push_back({&block_mesh_, {{0, 0, gz - kHalf}, {0, 0, 0, 1}}, colours_[layout.held]});
    }
  }

  render3d::Camera DefaultCamera() const override {
    const float half_width = SlotX(blocks_.size() - 1) + kSpacing;
    const float d = std::max(0.45f, 2.6f * half_width);
    render3d::Camera c;
    c.target = {0, 0, 0.08f};
    c.eye = {0, -d * 0.85f, 0.08f + d * 0.5f};
    c.fov_y_deg = 40;
    return c;
  }

 private:
  BlocksTask()
      : box_(btVector3(kHalf, kHalf, kHalf)),
        block_mesh_(render3d::MakeBox({kHalf, kHalf, kHalf})),
        gripper_mesh_(render3d::MakeBox({0.04f, 0.03f, 0.015f})) {
    spec_.shape = &box_;
    spec_.mass = 0.1f;
  }

  absl::Status Setup(std::shared_ptr<const PddlTask> symbolic, const ViewOptions& view) {
    const TaskInfo& info = symbolic->info();
    SYM_ASSIGN_OR_RETURN(rules_, BlocksRules::For(symbolic->domain(), info));
    blocks_ = rules_.blocks();
    if (blocks_.size() > 64) {
      return absl::InvalidArgumentError("bullet-blocks: at most 64 blocks fit on the table");
    }
    const int n = blocks_.size();
    auto index = [&](const std::string& name) {
      return static_cast<int>(std::find(blocks_.begin(), blocks_.end(), name) - blocks_.begin());
    };
    for (const GroundAction& a : info.actions) {
      SkillCall call;
      if (a.name == "pick-up" || a.name == "pickup") {
        call.skill = Skill::kPickUp;
      } else if (a.name == "put-down" || a.name == "putdown") {
        call.skill = Skill::kPutDown;
      } else if (a.name == "stack") {
        call.skill = Skill::kStack;
      } else if (a.name == "unstack") {
        call.skill = Skill::kUnstack;
      } else {
        return absl::InvalidArgumentError(
            absl::StrCat("bullet-blocks has no skill for action '", a.name,
                         "' (known: pick-up, put-down, stack, unstack)"));
      }
      const size_t want = (call.skill == Skill::kStack || call.skill == Skill::kUnstack) ? 2 : 1;
      std::vector<int> args;
      for (const std::string& arg : a.args) {
        if (index(arg) < n) args.push_back(index(arg));
      }
      if (args.size() != want) {
        return absl::InvalidArgumentError(absl::StrCat("bullet-blocks: action ", a.ToString(),
                                                       " does not name ", want, " block(s)"));
      }
      call.x = args[0];
      if (want == 2) call.y = args[1];
      skills_.push_back(call);
    }
    for (int i = 0; i < n; ++i) colours_.push_back(ObjectColour(blocks_[i], i));
    table_mesh_ = render3d::MakeBox({SlotX(n - 1) + kSpacing, 0.12f, 0.01f});
    return Init(std::move(symbolic), view, rules_.SceneAtoms());
  }

  // The settled initial scene with `block` given `velocity`: Bullet settles every block (no
  // stability limits: things fall), each cube is re-expressed with the face nearest to up as its
  // top (a cube looks the same on any face), and the initial state is read off the result.
  absl::Status KnockInitial(const std::string& block, std::array<float, 3> velocity) {
    const int x =
        static_cast<int>(std::find(blocks_.begin(), blocks_.end(), block) - blocks_.begin());
    if (x == static_cast<int>(blocks_.size())) {
      return absl::InvalidArgumentError(absl::StrCat("knock_block: no block '", block, "'"));
    }
    SYM_ASSIGN_OR_RETURN(Layout layout, LayoutOf(info_.initial.view()));
    if (x == layout.held) {
      return absl::InvalidArgumentError(absl::StrCat("knock_block: ", block, " is held"));
    }
    std::vector<int> all;
    for (int i = 0; i < static_cast<int>(blocks_.size()); ++i) {
      if (i != layout.held) all.push_back(i);
    }
    std::vector<SimBody> bodies = Bodies(layout, all);
    bodies[statics_.size() + (std::find(all.begin(), all.end(), x) - all.begin())].velocity =
        velocity;
    SettleResult settled;
    {
      ScratchPool::Lease scratch = pool_.Get();
      SettleParams params = settle_;
      params.max_steps = std::max(params.max_steps, 1200);  // a fall takes longer than a placement
      settled = scratch->Settle(bodies, params);
    }
    if (!settled.at_rest) {
      return absl::InvalidArgumentError(
          absl::StrCat("knock_block: the scene did not come to rest after knocking ", block));
    }
    Place(all, settled.poses, layout);
    for (int i : all) layout.poses[i] = TopUp(layout.poses[i]);
    absl::StatusOr<std::vector<uint64_t>> bits = ReadBack(layout, info_.initial.bits);
    if (!bits.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("knock_block: the scene after knocking ",
                                                     block,
                                                     " cannot be read: ", bits.status().message()));
    }
    info_.initial.bits = std::move(*bits);
    info_.initial.snapshot = EncodeLayout(layout);
    return absl::OkStatus();
  }

  // The same cube with the local axis nearest to world up as its z axis.
  static BodyPose TopUp(const BodyPose& pose) {
    const btQuaternion q(pose.rotation[0], pose.rotation[1], pose.rotation[2], pose.rotation[3]);
    const btMatrix3x3 m(q);
    // Rotations taking local z to +-x, +-y, +-z.
    const std::pair<btVector3, btQuaternion> faces[] = {
        {{0, 0, 1}, btQuaternion::getIdentity()},
        {{0, 0, -1}, btQuaternion(btVector3(1, 0, 0), SIMD_PI)},
        {{1, 0, 0}, btQuaternion(btVector3(0, 1, 0), SIMD_HALF_PI)},
        {{-1, 0, 0}, btQuaternion(btVector3(0, 1, 0), -SIMD_HALF_PI)},
        {{0, 1, 0}, btQuaternion(btVector3(1, 0, 0), -SIMD_HALF_PI)},
        {{0, -1, 0}, btQuaternion(btVector3(1, 0, 0), SIMD_HALF_PI)}};
    size_t best = 0;
    for (size_t k = 1; k < std::size(faces); ++k) {
      if ((m * faces[k].first).z() > (m * faces[best].first).z()) best = k;
    }
    const btQuaternion up = q * faces[best].second;
    BodyPose out = pose;
    out.rotation = {static_cast<float>(up.x()), static_cast<float>(up.y()),
                    static_cast<float>(up.z()), static_cast<float>(up.w())};
    return out.Quantised();
  }

  float SlotX(int slot) const {
    return (slot - (static_cast<int>(blocks_.size()) - 1) * 0.5f) * kSpacing;
  }

  // `y` and every block under it, top down (from the PDDL state, which the layout matches).
  std::vector<int> Chain(int y, absl::Span<const uint64_t> bits) const {
    const int n = blocks_.size();
    std::vector<int> chain;
    for (int b = y; b >= 0 && static_cast<int>(chain.size()) <= n;) {
      chain.push_back(b);
      int below = -1;
      for (int j = 0; j < n; ++j) {
        if (HasBit(bits, rules_.on(b, j))) below = j;
      }
      b = below;
    }
    std::reverse(chain.begin(), chain.end());  // bottom up: canonical load order
    return chain;
  }

  // The blocks other than `x` that `x` can touch before the stability limit trips: those whose
  // centre lies within two half-diagonals plus the limit and the drop gap of x's centre, per axis.
  std::vector<int> WithinReach(const Layout& layout, int x) const {
    const float reach = 2 * std::sqrt(2.0f) * kHalf + limits_.max_displacement + 2 * kDropGap;
    const float reach_z = 2 * kHalf + limits_.max_displacement + 2 * kDropGap;
    const BodyPose& px = layout.poses[x];
    std::vector<int> near;
    for (int j = 0; j < static_cast<int>(blocks_.size()); ++j) {
      if (j == x || j == layout.held) continue;
      const BodyPose& q = layout.poses[j];
      if (std::fabs(q.position[0] - px.position[0]) < reach &&
          std::fabs(q.position[1] - px.position[1]) < reach &&
          std::fabs(q.position[2] - px.position[2]) < reach_z) {
        near.push_back(j);
      }
    }
    return near;
  }

  // Rigid-body statics of a tower (bottom up): every block rests on its support's top face, so
  // the tower stands iff, at every interface, the centre of mass of the blocks above lies inside
  // the contact patch (the overlap of the two faces), with a margin: a load on the very edge
  // tips at the slightest disturbance. Bullet settles the placed block; this decides whether
  // the blocks below, at rest and held in place during that settle, bear it.
  bool Balanced(const Layout& layout, const std::vector<int>& tower, std::string* why) const {
    constexpr float kMargin = 0.0005f;  // m
    for (size_t i = tower.size(); i-- > 1;) {
      float cx = 0, cy = 0;
      for (size_t k = i; k < tower.size(); ++k) {
        cx += layout.poses[tower[k]].position[0];
        cy += layout.poses[tower[k]].position[1];
      }
      const float n = static_cast<float>(tower.size() - i);
      const std::vector<Point2> patch =
          ClipConvex(Face(layout.poses[tower[i - 1]]), Face(layout.poses[tower[i]]));
      const float inside = InsideDistance(patch, {cx / n, cy / n});
      if (inside < kMargin) {
        *why = absl::StrCat("the ", tower.size() - i, " block(s) from ", blocks_[tower[i]],
                            " up would tip over the edge of ", blocks_[tower[i - 1]],
                            ": their centre of mass is ", -inside * 1000,
                            " mm outside its contact face");
        return false;
      }
    }
    return true;
  }

  // A block's square face seen from above, counter-clockwise.
  std::vector<Point2> Face(const BodyPose& p) const {
    const float yaw = p.Yaw(), c = std::cos(yaw), s = std::sin(yaw);
    std::vector<Point2> face;
    for (auto [u, v] : {std::pair{-1, -1}, std::pair{1, -1}, std::pair{1, 1}, std::pair{-1, 1}}) {
      face.push_back(
          {p.position[0] + kHalf * (c * u - s * v), p.position[1] + kHalf * (s * u + c * v)});
    }
    return face;
  }

  std::optional<int> FreeSlot(const Layout& layout) const {
    for (int s = 0; s < static_cast<int>(blocks_.size()); ++s) {
      bool used = false;
      for (int i = 0; i < static_cast<int>(blocks_.size()) && !used; ++i) {
        if (i == layout.held) continue;
        used = std::fabs(layout.poses[i].position[0] - SlotX(s)) < kSpacing * 0.5f &&
               std::fabs(layout.poses[i].position[1]) < kSpacing * 0.5f;
      }
      if (!used) return s;
    }
    return std::nullopt;
  }

  btBoxShape box_;
  BodySpec spec_;
  float place_offset_ = 0;
  std::vector<std::string> blocks_;
  BlocksRules rules_;  // the scene's atoms and the acceptance rule (sim/pddl/scene_rules.h)
  std::vector<SkillCall> skills_;
  std::vector<render3d::Rgb> colours_;
  render3d::Mesh block_mesh_, gripper_mesh_, table_mesh_;
};

}  // namespace

absl::StatusOr<std::shared_ptr<const PhysicsTask>> CompileBulletBlocks(
    const TaskSpec& spec, const Options& options, const CompileBudget& budget) {
  return BlocksTask::Create(spec, options, budget);
}

}  // namespace symbolizer::sim::bullet

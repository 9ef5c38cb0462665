// The kitchen: surfaces are regions of the worktop (front row of item slots), vessels stand in
// the back row as static Bullet bodies (floor plus four walls), lids are free cylinders that
// rest on a vessel's walls when it is closed, food items are small boxes drawn as ellipsoids.
#include "sim/kitchen/kitchen_world.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "btBulletDynamicsCommon.h"
#include "core/util/status_macros.h"
#include "sim/sym_sim_data.h"

namespace symbolizer::sim::kitchen {

absl::string_view KitchenDomain() { return data::EmbeddedFile("kitchen/kitchen.pddl"); }

namespace {

using bullet::BodyPose;
using bullet::BodySpec;
using bullet::Layout;
using bullet::PhysicsTask;
using bullet::Scratch;
using bullet::SimBody;
using bullet::ViewOptions;
using render3d::Rgb;

constexpr float kRegionWidth = 0.46f;  // one surface's worktop region: 2 x 2 item slots
constexpr float kRegionGap = 0.04f;
constexpr float kSlotPitch = 0.23f;
constexpr int kSurfaceSlots = 4;
constexpr float kFrontY = -0.07f;   // first row of item slots (the second is one pitch nearer)
constexpr float kBackY = 0.17f;     // vessels
constexpr float kRegionY = -0.06f;  // worktop centre line and half depth
constexpr float kDepth = 0.36f;
constexpr float kFloorTop = 0.01f;  // vessel floor thickness
constexpr float kWall = 0.01f;
constexpr float kVesselSlotPitch = 0.045f;
constexpr int kVesselSlots = 3;
constexpr float kLidHalf = 0.006f;
constexpr float kDropGap = 0.001f;
constexpr float kEps = 0.003f;
constexpr float kTiltLimit = 10.0f;
constexpr int kMaxItems = 4;

struct FoodLook {
  const char* name;
  float hx, hy, hz;
  Rgb colour;
};
constexpr FoodLook kFoods[] = {
    {"sweetpotato", 0.032f, 0.02f, 0.018f, {150, 70, 90}},
    {"carrot", 0.045f, 0.012f, 0.012f, {245, 130, 20}},
    {"zucchini", 0.05f, 0.016f, 0.016f, {50, 130, 50}},
    {"tomato", 0.02f, 0.02f, 0.019f, {215, 30, 30}},
    {"potato", 0.03f, 0.02f, 0.018f, {170, 120, 65}},
    {"egg", 0.016f, 0.016f, 0.02f, {245, 240, 230}},
    {"onion", 0.021f, 0.021f, 0.02f, {225, 200, 150}},
};

struct Surface {
  std::string name;
  float x0 = 0, x1 = 0;
  Rgb colour;
};

struct Vessel {
  std::string name;
  float cx = 0, cy = kBackY;
  float inner = 0.08f;   // interior half size (physics walls' inner faces)
  float height = 0.07f;  // rim height
  Rgb colour;
};

struct Item {
  std::string name;
  bool is_lid = false;
  int lid_of = -1;  // vessel index, for lids
  float hx = 0.02f, hy = 0.02f, hz = 0.02f;
  Rgb colour;
};

enum class Skill { kPick, kPlace, kPlaceIn, kClose };
struct SkillCall {
  Skill skill;
  int item = -1;
  int place = -1;  // surface or vessel index
};

class KitchenTask final : public PhysicsTask {
 public:
  // `options` read against ViewOptions::Schema().
  static absl::StatusOr<std::shared_ptr<const PhysicsTask>> Create(const TaskSpec& spec,
                                                                   const Options& options,
                                                                   const CompileBudget& budget) {
    SYM_ASSIGN_OR_RETURN(ViewOptions view, ViewOptions::From(options, "kitchen"));
    SYM_ASSIGN_OR_RETURN(std::shared_ptr<const PddlTask> symbolic,
                         bullet::CompileSymbolic(spec, KitchenDomain(), budget));
    auto task = std::shared_ptr<KitchenTask>(new KitchenTask());
    SYM_RETURN_IF_ERROR(task->Setup(std::move(symbolic), view));
    return std::shared_ptr<const PhysicsTask>(std::move(task));
  }

 protected:
  size_t NumBodies() const override { return items_.size(); }
  const BodySpec* SpecOf(int body) const override { return &specs_[body]; }

  std::optional<Layout> Simulate(const Layout& parent, absl::Span<const uint64_t>, ActionId action,
                                 Scratch& scratch, std::string* why) const override {
    const SkillCall& call = skills_[action];
    Layout next = parent;
    std::vector<int> settle;
    const Item& it = items_[call.item];
    switch (call.skill) {
      case Skill::kPick:
        next.held = call.item;
        next.poses[call.item] = BodyPose{};
        return next;  // lifting an item off cannot disturb the rest
      case Skill::kPlace: {
        std::optional<int> slot = FreeSurfaceSlot(parent, call.place);
        if (!slot) {
          *why = absl::StrCat(surfaces_[call.place].name, " has no free slot");
          return std::nullopt;
        }
        next.held = -1;
        next.poses[call.item] = BodyPose{};
        next.poses[call.item].position = {SurfaceSlotX(call.place, *slot), SurfaceSlotY(*slot),
                                          HalfHeight(it) + kDropGap};
        settle = {call.item};
        break;
      }
      case Skill::kPlaceIn: {
        const Vessel& v = vessels_[call.place];
        std::optional<int> slot = FreeVesselSlot(parent, call.place);
        if (!slot) {
          *why = absl::StrCat(v.name, " is full");
          return std::nullopt;
        }
        next.held = -1;
        next.poses[call.item] = BodyPose{};
        next.poses[call.item].position = {v.cx, VesselSlotY(call.place, *slot),
                                          kFloorTop + HalfHeight(it) + kDropGap};
        for (int i = 0; i < static_cast<int>(items_.size()); ++i) {
          if (i != parent.held && InVessel(parent.poses[i], items_[i], call.place))
            settle.push_back(i);
        }
        settle.push_back(call.item);
        break;
      }
      case Skill::kClose: {
        const Vessel& v = vessels_[call.place];
        next.held = -1;
        next.poses[call.item] = BodyPose{};
        next.poses[call.item].position = {v.cx, v.cy, v.height + kLidHalf + kDropGap};
        settle = {call.item};
        break;
      }
    }
    std::optional<std::vector<BodyPose>> settled = SettleStable(scratch, Bodies(next, settle), why);
    if (!settled) return std::nullopt;
    Place(settle, *settled, next);
    return next;
  }

  absl::Status ReadGeometry(const Layout& layout, std::vector<uint64_t>& bits) const override {
    auto set = [&](int atom, bool domain_has, const std::string& what) -> absl::Status {
      if (atom < 0) {
        if (!domain_has) return absl::OkStatus();
        return absl::InvalidArgumentError(
            absl::StrCat("the geometry shows ", what, ", which is outside the atom space"));
      }
      SetBit(bits, atom);
      return absl::OkStatus();
    };
    std::vector<bool> closed(vessels_.size(), false);
    for (int i = 0; i < static_cast<int>(items_.size()); ++i) {
      const Item& it = items_[i];
      if (i == layout.held) {
        SYM_RETURN_IF_ERROR(set(holding_[i], true, absl::StrCat("(holding ", it.name, ")")));
        continue;
      }
      const BodyPose& p = layout.poses[i];
      if (p.TiltDegrees() > kTiltLimit) {
        return absl::InvalidArgumentError(
            absl::StrCat(it.name, " is tilted ", p.TiltDegrees(), " degrees"));
      }
      int rim = it.is_lid ? OnRim(p) : -1;
      if (rim >= 0) {
        closed[rim] = true;
        continue;
      }
      bool placed = false;
      for (int v = 0; v < static_cast<int>(vessels_.size()) && !placed; ++v) {
        if (!InVessel(p, it, v)) continue;
        SYM_RETURN_IF_ERROR(set(in_[i * vessels_.size() + v], true,
                                absl::StrCat("(in ", it.name, " ", vessels_[v].name, ")")));
        placed = true;
      }
      for (int s = 0; s < static_cast<int>(surfaces_.size()) && !placed; ++s) {
        if (!OnSurface(p, it, s)) continue;
        SYM_RETURN_IF_ERROR(set(on_[i * surfaces_.size() + s], true,
                                absl::StrCat("(on ", it.name, " ", surfaces_[s].name, ")")));
        placed = true;
      }
      if (!placed) {
        return absl::InvalidArgumentError(absl::StrCat(it.name, " is not resting on any place"));
      }
    }
    for (size_t v = 0; v < vessels_.size(); ++v) {
      const std::string& n = vessels_[v].name;
      if (closed[v]) {
        SYM_RETURN_IF_ERROR(set(closed_[v], has_closed_, absl::StrCat("(closed ", n, ")")));
      } else {
        SYM_RETURN_IF_ERROR(set(open_[v], has_open_, absl::StrCat("(open ", n, ")")));
      }
    }
    if (layout.held < 0) SYM_RETURN_IF_ERROR(set(handempty_, has_handempty_, "(handempty)"));
    return absl::OkStatus();
  }

  absl::StatusOr<Layout> CanonicalLayout(absl::Span<const uint64_t> bits) const override {
    const int ni = items_.size(), ns = surfaces_.size(), nv = vessels_.size();
    Layout layout;
    layout.poses.resize(ni);
    std::vector<int> surface_of(ni, -1), vessel_of(ni, -1), rim_of(ni, -1);
    for (int v = 0; v < nv; ++v) {
      bool closed = HasBit(bits, closed_[v]), open = HasBit(bits, open_[v]);
      if (has_open_ && has_closed_ && closed == open) {
        return absl::InvalidArgumentError(
            absl::StrCat(vessels_[v].name, " must be either open or closed"));
      }
      if (!closed && !open && has_open_) {
        return absl::InvalidArgumentError(absl::StrCat("(open ", vessels_[v].name, ") is missing"));
      }
      if (!closed) continue;
      int lid = -1;
      for (int i = 0; i < ni; ++i) {
        if (items_[i].lid_of == v) lid = i;
      }
      if (lid < 0) {
        return absl::InvalidArgumentError(absl::StrCat(
            vessels_[v].name, " is closed but no lid is (lidof ?l ", vessels_[v].name, ")"));
      }
      rim_of[lid] = v;
    }
    for (int i = 0; i < ni; ++i) {
      std::vector<std::string> places;
      if (rim_of[i] >= 0) places.push_back(absl::StrCat("on top of ", vessels_[rim_of[i]].name));
      if (HasBit(bits, holding_[i])) {
        places.push_back("in the gripper");
        if (layout.held >= 0) {
          return absl::InvalidArgumentError(absl::StrCat(
              "the gripper cannot hold both ", items_[layout.held].name, " and ", items_[i].name));
        }
        layout.held = i;
      }
      for (int s = 0; s < ns; ++s) {
        if (HasBit(bits, on_[i * ns + s])) places.push_back(surfaces_[s].name), surface_of[i] = s;
      }
      for (int v = 0; v < nv; ++v) {
        if (HasBit(bits, in_[i * nv + v]))
          places.push_back(absl::StrCat("in ", vessels_[v].name)), vessel_of[i] = v;
      }
      if (places.size() != 1) {
        return absl::InvalidArgumentError(
            places.empty()
                ? absl::StrCat(items_[i].name, " is nowhere (not on, in, held, or a closing lid)")
                : absl::StrCat(items_[i].name, " cannot be ", absl::StrJoin(places, " and "),
                               " at once"));
      }
    }
    if (has_handempty_ && HasBit(bits, handempty_) != (layout.held < 0)) {
      return absl::InvalidArgumentError(layout.held < 0
                                            ? "(handempty) is missing although nothing is held"
                                            : "(handempty) is stated although an item is held");
    }
    std::vector<int> used_surface(ns, 0), used_vessel(nv, 0);
    for (int i = 0; i < ni; ++i) {
      BodyPose& p = layout.poses[i];
      if (surface_of[i] >= 0) {
        int s = surface_of[i];
        if (used_surface[s] >= kSurfaceSlots) {
          return absl::InvalidArgumentError(
              absl::StrCat(surfaces_[s].name, " holds at most ", kSurfaceSlots, " items"));
        }
        p.position = {SurfaceSlotX(s, used_surface[s]), SurfaceSlotY(used_surface[s]),
                      HalfHeight(items_[i])};
        ++used_surface[s];
      } else if (vessel_of[i] >= 0) {
        int v = vessel_of[i];
        if (used_vessel[v] >= kVesselSlots) {
          return absl::InvalidArgumentError(
              absl::StrCat(vessels_[v].name, " holds at most ", kVesselSlots, " items"));
        }
        p.position = {vessels_[v].cx, VesselSlotY(v, used_vessel[v]++),
                      kFloorTop + HalfHeight(items_[i])};
      } else if (rim_of[i] >= 0) {
        const Vessel& v = vessels_[rim_of[i]];
        p.position = {v.cx, v.cy, v.height + kLidHalf};
      }
    }
    return layout;
  }

  void BuildScene(const Layout& layout, std::vector<render3d::Instance>& scene) const override {
    scene.push_back({&floor_mesh_, {{0, kRegionY, -0.06f}, {0, 0, 0, 1}}, {235, 235, 228}});
    for (size_t s = 0; s < surfaces_.size(); ++s) {
      float cx = 0.5f * (surfaces_[s].x0 + surfaces_[s].x1);
      scene.push_back({&region_mesh_, {{cx, kRegionY, -0.02f}, {0, 0, 0, 1}}, surfaces_[s].colour});
      if (absl::StrContains(surfaces_[s].name, "stove")) {
        for (int k = 0; k < kSurfaceSlots; ++k) {
          scene.push_back({&burner_mesh_,
                           {{SurfaceSlotX(s, k), SurfaceSlotY(k), 0.0005f}, {0, 0, 0, 1}},
                           {40, 40, 40}});
        }
      } else if (absl::StrContains(surfaces_[s].name, "sink")) {
        scene.push_back({&basin_mesh_,
                         {{cx, kFrontY - 0.5f * kSlotPitch, 0.0005f}, {0, 0, 0, 1}},
                         {150, 165, 175}});
      }
    }
    for (size_t v = 0; v < vessels_.size(); ++v) {
      scene.push_back({&vessel_meshes_[v],
                       {{vessels_[v].cx, vessels_[v].cy, 0}, {0, 0, 0, 1}},
                       vessels_[v].colour});
    }
    for (size_t i = 0; i < items_.size(); ++i) {
      render3d::Pose pose;
      if (static_cast<int>(i) == layout.held) {
        pose.position = {0, -0.05f, 0.45f};  // under the gripper
      } else {
        const BodyPose& p = layout.poses[i];
        pose.position = {p.position[0], p.position[1], p.position[2]};
        pose.rotation = {p.rotation[0], p.rotation[1], p.rotation[2], p.rotation[3]};
      }
      scene.push_back({&item_meshes_[i], pose, items_[i].colour});
      if (items_[i].is_lid) {
        render3d::Pose knob = pose;
        knob.position.z += kLidHalf + 0.01f;
        scene.push_back({&knob_mesh_, knob, {60, 60, 60}});
      }
    }
    float gz = 0.45f + (layout.held >= 0 ? HalfHeight(items_[layout.held]) : 0) + 0.02f;
    scene.push_back({&gripper_mesh_, {{0, -0.05f, gz}, {0, 0, 0, 1}}, {90, 90, 95}});
  }

  render3d::Camera DefaultCamera() const override {
    const float half_width = 0.5f * (surfaces_.back().x1 - surfaces_.front().x0);
    const float d = std::max(1.0f, 3.0f * half_width);
    render3d::Camera c;
    c.target = {0, 0.0f, 0.0f};
    c.eye = {0, -d * 0.6f, d * 0.8f};
    c.fov_y_deg = 40;
    return c;
  }

 private:
  KitchenTask() = default;

  absl::Status Setup(std::shared_ptr<const PddlTask> symbolic, const ViewOptions& view) {
    const pddl::Domain& domain = symbolic->domain();
    const TaskInfo& info = symbolic->info();
    info_ = info;
    for (const char* t : {"surface", "vessel", "food", "lid"}) {
      if (!domain.vocabulary().HasType(t)) {
        return absl::InvalidArgumentError(
            absl::StrCat("kitchen: the domain must declare the type '", t,
                         "' (see the built-in domain, sim/data/kitchen/kitchen.pddl)"));
      }
    }
    for (const Object& o : info.objects) {
      if (domain.IsSubtype(o.type, "surface")) {
        Surface s;
        s.name = o.name;
        surfaces_.push_back(s);
      } else if (domain.IsSubtype(o.type, "vessel")) {
        Vessel v;
        v.name = o.name;
        vessels_.push_back(v);
      } else if (domain.IsSubtype(o.type, "food") || domain.IsSubtype(o.type, "lid")) {
        Item it;
        it.name = o.name;
        it.is_lid = domain.IsSubtype(o.type, "lid");
        items_.push_back(it);
      }
    }
    if (surfaces_.empty()) return absl::InvalidArgumentError("kitchen: the problem has no surface");
    if (items_.empty())
      return absl::InvalidArgumentError("kitchen: the problem has no food or lid");
    if (static_cast<int>(items_.size()) > kMaxItems) {
      return absl::InvalidArgumentError(
          absl::StrCat("kitchen: at most ", kMaxItems,
                       " items (foods and lids), so that every surface and vessel "
                       "can always take one more; the problem has ",
                       items_.size()));
    }
    if (surfaces_.size() > 6 || vessels_.size() > 2 * surfaces_.size()) {
      return absl::InvalidArgumentError("kitchen: at most 6 surfaces and two vessels per surface");
    }
    const float total = surfaces_.size() * (kRegionWidth + kRegionGap) - kRegionGap;
    for (size_t s = 0; s < surfaces_.size(); ++s) {
      surfaces_[s].x0 = -0.5f * total + s * (kRegionWidth + kRegionGap);
      surfaces_[s].x1 = surfaces_[s].x0 + kRegionWidth;
      const std::string& n = surfaces_[s].name;
      surfaces_[s].colour = absl::StrContains(n, "stove")     ? Rgb{70, 70, 75}
                            : absl::StrContains(n, "sink")    ? Rgb{190, 200, 208}
                            : absl::StrContains(n, "counter") ? Rgb{196, 160, 112}
                                                              : bullet::ObjectColour(n, s + 3);
    }
    // Vessels in the back row: on the stove when there is one (up to three), else spread evenly
    // across the worktop.
    int stove = -1;
    for (size_t s = 0; s < surfaces_.size(); ++s) {
      if (absl::StrContains(surfaces_[s].name, "stove")) stove = s;
    }
    const bool on_stove = stove >= 0 && vessels_.size() <= 2;
    for (size_t v = 0; v < vessels_.size(); ++v) {
      Vessel& ves = vessels_[v];
      ves.cx = on_stove ? surfaces_[stove].x0 + (v + 0.5f) * kRegionWidth / vessels_.size()
                        : -0.5f * total + (v + 0.5f) * total / vessels_.size();
      const std::string& n = ves.name;
      if (absl::StrContains(n, "braiser")) {
        ves.inner = 0.085f, ves.height = 0.07f, ves.colour = {35, 70, 140};
      } else if (absl::StrContains(n, "pot")) {
        ves.inner = 0.075f, ves.height = 0.12f, ves.colour = {160, 160, 170};
      } else if (absl::StrContains(n, "pan")) {
        ves.inner = 0.08f, ves.height = 0.035f, ves.colour = {45, 45, 50};
      } else {
        ves.inner = 0.08f, ves.height = 0.08f, ves.colour = bullet::ObjectColour(n, v + 5);
      }
    }
    // Static atoms: which lid belongs to which vessel.
    auto vessel_index = [&](const std::string& n) {
      for (size_t v = 0; v < vessels_.size(); ++v) {
        if (vessels_[v].name == n) return static_cast<int>(v);
      }
      return -1;
    };
    for (const Atom& a : symbolic->problem().init) {
      if (a.predicate != "lidof" || a.args.size() != 2) continue;
      for (Item& it : items_) {
        if (it.name != a.args[0]) continue;
        if (it.lid_of >= 0) {
          return absl::InvalidArgumentError(
              absl::StrCat("lid ", it.name, " cannot fit two vessels"));
        }
        it.lid_of = vessel_index(a.args[1]);
      }
    }
    for (size_t i = 0; i < items_.size(); ++i) {
      Item& it = items_[i];
      if (it.is_lid) {
        float r = (it.lid_of >= 0 ? vessels_[it.lid_of].inner : 0.08f) + 0.025f;
        it.hx = it.hy = r;
        it.hz = kLidHalf;
        it.colour = it.lid_of >= 0 ? vessels_[it.lid_of].colour : Rgb{120, 120, 130};
        shapes_.push_back(std::make_unique<btCylinderShapeZ>(btVector3(r, r, kLidHalf)));
        item_meshes_.push_back(render3d::MakeCylinder(r, kLidHalf, 32));
      } else {
        it.colour = bullet::ObjectColour(it.name, i);
        for (const FoodLook& f : kFoods) {
          if (absl::StrContains(it.name, f.name)) {
            it.hx = f.hx, it.hy = f.hy, it.hz = f.hz, it.colour = f.colour;
            break;
          }
        }
        shapes_.push_back(std::make_unique<btBoxShape>(btVector3(it.hx, it.hy, it.hz)));
        item_meshes_.push_back(render3d::MakeEllipsoid({it.hx, it.hy, it.hz}, 8, 16));
      }
    }
    specs_.resize(items_.size());
    for (size_t i = 0; i < items_.size(); ++i) {
      specs_[i].shape = shapes_[i].get();
      specs_[i].mass = items_[i].is_lid ? 0.4f : 0.1f;
    }
    // Static vessel bodies: a floor slab and four walls each.
    for (const Vessel& v : vessels_) {
      const float a = v.inner;
      auto add = [&](float hx, float hy, float hz, float x, float y, float z) {
        static_shapes_.push_back(std::make_unique<btBoxShape>(btVector3(hx, hy, hz)));
        static_specs_.push_back(std::make_unique<BodySpec>());
        static_specs_.back()->shape = static_shapes_.back().get();
        static_specs_.back()->mass = 0;
        SimBody b;
        b.spec = static_specs_.back().get();
        b.pose.position = {x, y, z};
        statics_.push_back(b);
      };
      add(a + kWall, a + kWall, kFloorTop * 0.5f, v.cx, v.cy, kFloorTop * 0.5f);
      add(kWall * 0.5f, a + kWall, v.height * 0.5f, v.cx - a - kWall * 0.5f, v.cy, v.height * 0.5f);
      add(kWall * 0.5f, a + kWall, v.height * 0.5f, v.cx + a + kWall * 0.5f, v.cy, v.height * 0.5f);
      add(a, kWall * 0.5f, v.height * 0.5f, v.cx, v.cy - a - kWall * 0.5f, v.height * 0.5f);
      add(a, kWall * 0.5f, v.height * 0.5f, v.cx, v.cy + a + kWall * 0.5f, v.height * 0.5f);
      vessel_meshes_.push_back(render3d::MakeVessel(a + 0.02f, v.height, kWall, 32));
    }
    floor_mesh_ = render3d::MakeBox({0.5f * total + 0.1f, kDepth + 0.1f, 0.02f});
    region_mesh_ = render3d::MakeBox({0.5f * kRegionWidth, kDepth, 0.02f});
    burner_mesh_ = render3d::MakeCylinder(0.07f, 0.0005f, 24);
    basin_mesh_ = render3d::MakeBox({0.5f * kRegionWidth - 0.02f, kSlotPitch, 0.0005f});
    knob_mesh_ = render3d::MakeCylinder(0.012f, 0.01f, 12);
    gripper_mesh_ = render3d::MakeBox({0.06f, 0.03f, 0.015f});
    // Atom ids.
    const int ni = items_.size(), ns = surfaces_.size(), nv = vessels_.size();
    std::vector<int> owned;
    on_.assign(ni * ns, -1);
    in_.assign(ni * nv, -1);
    holding_.assign(ni, -1);
    open_.assign(nv, -1);
    closed_.assign(nv, -1);
    for (int i = 0; i < ni; ++i) {
      holding_[i] = AtomIdOf("holding", {items_[i].name});
      owned.push_back(holding_[i]);
      for (int s = 0; s < ns; ++s) {
        on_[i * ns + s] = AtomIdOf("on", {items_[i].name, surfaces_[s].name});
        owned.push_back(on_[i * ns + s]);
      }
      for (int v = 0; v < nv; ++v) {
        in_[i * nv + v] = AtomIdOf("in", {items_[i].name, vessels_[v].name});
        owned.push_back(in_[i * nv + v]);
      }
    }
    for (int v = 0; v < nv; ++v) {
      open_[v] = AtomIdOf("open", {vessels_[v].name});
      closed_[v] = AtomIdOf("closed", {vessels_[v].name});
      owned.push_back(open_[v]);
      owned.push_back(closed_[v]);
    }
    handempty_ = AtomIdOf("handempty", {});
    owned.push_back(handempty_);
    has_open_ = domain.FindPredicate("open") != nullptr;
    has_closed_ = domain.FindPredicate("closed") != nullptr;
    has_handempty_ = domain.FindPredicate("handempty") != nullptr;
    // Skills.
    auto find = [](const auto& list, const std::string& n) {
      for (size_t k = 0; k < list.size(); ++k) {
        if (list[k].name == n) return static_cast<int>(k);
      }
      return -1;
    };
    for (const GroundAction& a : info.actions) {
      SkillCall call;
      if (a.args.size() != 2) {
        return absl::InvalidArgumentError(absl::StrCat("kitchen has no skill for ", a.ToString()));
      }
      call.item = find(items_, a.args[0]);
      if (a.name == "pick" || a.name == "pick-from" || a.name == "open") {
        call.skill = Skill::kPick;
      } else if (a.name == "place") {
        call.skill = Skill::kPlace;
        call.place = find(surfaces_, a.args[1]);
      } else if (a.name == "place-in") {
        call.skill = Skill::kPlaceIn;
        call.place = find(vessels_, a.args[1]);
      } else if (a.name == "close") {
        call.skill = Skill::kClose;
        call.place = find(vessels_, a.args[1]);
      } else {
        return absl::InvalidArgumentError(
            absl::StrCat("kitchen has no skill for action '", a.name,
                         "' (known: pick, pick-from, place, place-in, open, close)"));
      }
      if (call.item < 0 || (call.skill != Skill::kPick && call.place < 0)) {
        return absl::InvalidArgumentError(
            absl::StrCat("kitchen: action ", a.ToString(), " does not name an item and a place"));
      }
      skills_.push_back(call);
    }
    return Init(std::move(symbolic), view, owned);
  }

  float HalfHeight(const Item& it) const { return it.hz; }
  float SurfaceSlotX(int s, int k) const { return surfaces_[s].x0 + kSlotPitch * ((k % 2) + 0.5f); }
  float SurfaceSlotY(int k) const { return kFrontY - kSlotPitch * (k / 2); }
  float VesselSlotY(int v, int k) const { return vessels_[v].cy + kVesselSlotPitch * (k - 1); }

  bool InVessel(const BodyPose& p, const Item& it, int v) const {
    const Vessel& ves = vessels_[v];
    return std::fabs(p.position[0] - ves.cx) <= ves.inner &&
           std::fabs(p.position[1] - ves.cy) <= ves.inner &&
           std::fabs(p.position[2] - it.hz - kFloorTop) <= kEps;
  }
  bool OnSurface(const BodyPose& p, const Item& it, int s) const {
    return std::fabs(p.position[2] - it.hz) <= kEps && p.position[0] >= surfaces_[s].x0 &&
           p.position[0] <= surfaces_[s].x1 && std::fabs(p.position[1] - kRegionY) <= kDepth;
  }
  // The vessel whose rim a lid rests on, or -1.
  int OnRim(const BodyPose& p) const {
    for (size_t v = 0; v < vessels_.size(); ++v) {
      const Vessel& ves = vessels_[v];
      if (std::hypot(p.position[0] - ves.cx, p.position[1] - ves.cy) <= 0.01f &&
          std::fabs(p.position[2] - kLidHalf - ves.height) <= kEps) {
        return v;
      }
    }
    return -1;
  }

  std::optional<int> FreeSurfaceSlot(const Layout& layout, int s) const {
    for (int k = 0; k < kSurfaceSlots; ++k) {
      bool used = false;
      for (int i = 0; i < static_cast<int>(items_.size()) && !used; ++i) {
        if (i == layout.held) continue;
        const BodyPose& p = layout.poses[i];
        used = std::fabs(p.position[0] - SurfaceSlotX(s, k)) < 0.5f * kSlotPitch &&
               std::fabs(p.position[1] - SurfaceSlotY(k)) < 0.5f * kSlotPitch &&
               p.position[2] < 0.05f;
      }
      if (!used) return k;
    }
    return std::nullopt;
  }
  std::optional<int> FreeVesselSlot(const Layout& layout, int v) const {
    for (int k = 0; k < kVesselSlots; ++k) {
      bool used = false;
      for (int i = 0; i < static_cast<int>(items_.size()) && !used; ++i) {
        if (i == layout.held || !InVessel(layout.poses[i], items_[i], v)) continue;
        used = std::fabs(layout.poses[i].position[1] - VesselSlotY(v, k)) < 0.5f * kVesselSlotPitch;
      }
      if (!used) return k;
    }
    return std::nullopt;
  }

  std::vector<Surface> surfaces_;
  std::vector<Vessel> vessels_;
  std::vector<Item> items_;
  std::vector<SkillCall> skills_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_, static_shapes_;
  std::vector<BodySpec> specs_;
  std::vector<std::unique_ptr<BodySpec>> static_specs_;
  std::vector<int> on_, in_, holding_, open_, closed_;
  int handempty_ = -1;
  bool has_open_ = true, has_closed_ = true, has_handempty_ = true;
  std::vector<render3d::Mesh> item_meshes_, vessel_meshes_;
  render3d::Mesh floor_mesh_, region_mesh_, burner_mesh_, basin_mesh_, knob_mesh_, gripper_mesh_;
};

std::string Problem(const std::string& name, const std::string& init, const std::string& goal) {
  return absl::StrCat(
      "(define (problem ", name, ") (:domain kitchen)\n",
      "  (:objects counter stove sink - surface braiser pot - vessel braiserlid - lid\n",
      "            carrot tomato potato - food)\n",
      "  (:init (handempty) (lidof braiserlid braiser) ", init, ")\n", "  (:goal ", goal, "))\n");
}

class KitchenWorld final : public World {
 public:
  OptionSchema options() const override { return ViewOptions::Schema(); }
  absl::string_view BuiltinDomain() const override { return KitchenDomain(); }

 private:
  absl::StatusOr<std::shared_ptr<const WorldTask>> DoCompile(
      const TaskSpec& spec, const Options& options, const CompileBudget& budget) const override {
    SYM_ASSIGN_OR_RETURN(std::shared_ptr<const PhysicsTask> task,
                         KitchenTask::Create(spec, options, budget));
    return std::shared_ptr<const WorldTask>(std::move(task));
  }
};

}  // namespace

absl::StatusOr<std::shared_ptr<const PhysicsTask>> CompileKitchen(const TaskSpec& spec) {
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const WorldTask> task, KitchenWorld().Compile(spec));
  return std::static_pointer_cast<const PhysicsTask>(std::move(task));
}

std::vector<TaskSpec> KitchenExamples() {
  const std::string init =
      "(closed braiser) (open pot) (on carrot counter) (on tomato counter) (in potato braiser)";
  return {
      TaskSpec{"kitchen", std::string(KitchenDomain()),
               Problem("pick-braiser-lid", init, "(holding braiserlid)"), "{}"},
      TaskSpec{"kitchen", std::string(KitchenDomain()),
               Problem("carrot-in-pot", init, "(in carrot pot)"), "{}"},
      TaskSpec{"kitchen", std::string(KitchenDomain()),
               Problem("tomato-in-braiser", init,
                       "(and (in tomato braiser) (closed braiser) (on potato stove))"),
               "{}"},
  };
}

}  // namespace symbolizer::sim::kitchen

namespace symbolizer::sim {

void RegisterKitchenWorlds(WorldRegistry& registry) {
  registry.Register(WorldEntry{
      "kitchen",
      "3D tabletop kitchen (counter, stove, sink, braiser with lid, pot, food) with Bullet-settled "
      "pick / place / open / close, software-rendered",
      [] { return std::make_unique<kitchen::KitchenWorld>(); }, kitchen::KitchenExamples});
}

}  // namespace symbolizer::sim

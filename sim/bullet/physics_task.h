// The common frame of every physics-backed world (bullet-blocks, bullet-hanoi, kitchen). The
// symbolic side is a PddlTask: vocabulary, atom and action spaces, goal, and legality as PDDL
// applicability on the state's abstraction. The physical side is a Layout (body poses plus the
// held body) carried in State.snapshot. An action runs as a kinematic transfer then a Bullet
// settle in a leased scratch world, then a stability check; the successor's atoms are read back
// from the settled geometry and must agree with the PDDL prediction, otherwise the action is
// treated as physically failed (not applicable). Subclasses supply the skills, the read-back
// rules, the canonical layout of a set of atoms, and the scene to draw.
#ifndef SYMBOLIZER_SIM_BULLET_PHYSICS_TASK_H_
#define SYMBOLIZER_SIM_BULLET_PHYSICS_TASK_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/bullet/physics.h"
#include "sim/pddl/pddl_world.h"
#include "sim/render3d/render3d.h"
#include "sim/world/world.h"

namespace symbolizer::sim::bullet {

// View options shared by the physics worlds (TaskSpec::options_json; see Schema()).
struct ViewOptions {
  int width = 480;
  int height = 480;
  bool supersample = false;
  std::optional<render3d::Vec3> eye, target, up;
  std::optional<float> fov;

  // width, height, supersample and camera.
  static OptionSchema Schema();
  // From options read against a schema that includes Schema(). INVALID_ARGUMENT naming `world`
  // for a camera key or value it does not accept.
  static absl::StatusOr<ViewOptions> From(const Options& options, absl::string_view world);

  // Applies the overrides to a world's default camera.
  render3d::Camera Apply(render3d::Camera camera) const;
};

// The symbolic core of a physics task: the spec's problem over the spec's domain, or over
// `builtin_domain` when the spec has none, parsed and grounded within `budget` (its stop token
// and task limits, as the pddl world is).
absl::StatusOr<std::shared_ptr<const PddlTask>> CompileSymbolic(const TaskSpec& spec,
                                                                absl::string_view builtin_domain,
                                                                const CompileBudget& budget);

// What happened to one action (tests and diagnostics).
enum class Outcome { kApplied, kNotApplicable, kUnstable, kMismatch };

struct Trial {
  Outcome outcome = Outcome::kNotApplicable;
  Layout layout;               // the settled successor layout (kApplied, kMismatch)
  std::vector<uint64_t> bits;  // read back from `layout` (kApplied, kMismatch)
  std::string detail;          // why it failed
};

// Stability limits applied after every settle (documented in docs/physics.md).
struct StabilityLimits {
  float max_displacement = 0.005f;  // m, any simulated body vs. its pre-settle pose
  float max_tilt_deg = 5.0f;        // any simulated body after the settle
};

class PhysicsTask : public WorldTask {
 public:
  const TaskInfo& info() const override { return info_; }
  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) const override;
  absl::StatusOr<std::optional<State>> Step(StateView state, ActionId action) const override;
  std::vector<Atom> GroundTruth(StateView state) const override;
  absl::StatusOr<Observation> Render(StateView state, const RenderOptions& options) const override;

  const PddlTask& symbolic() const { return *symbolic_; }
  // Runs `action` physically from `state` whether or not the result agrees with PDDL.
  absl::StatusOr<Trial> Try(StateView state, ActionId action) const;
  // The layout of a state: its snapshot decoded and checked against its bits, or, for an empty
  // snapshot, the canonical layout of its atoms. INVALID_ARGUMENT when neither works.
  absl::StatusOr<Layout> LayoutOf(StateView state) const;
  // The atoms measured on `layout`; atoms the geometry does not own are copied from `base`.
  // INVALID_ARGUMENT naming the body whose geometry matches no rule.
  absl::StatusOr<std::vector<uint64_t>> ReadBack(const Layout& layout,
                                                 absl::Span<const uint64_t> base) const;
  // The raw image (no encoding), for benchmarks.
  absl::StatusOr<render3d::Image> RenderImage(StateView state, int width, int height) const;

 protected:
  PhysicsTask() = default;
  // Call last in a subclass's factory: sets info_ from the symbolic task and builds the initial
  // layout (INVALID_ARGUMENT when the initial atoms cannot be realised or do not settle).
  // `geometric_atoms` are the atoms the geometry owns (-1 entries are ignored).
  absl::Status Init(std::shared_ptr<const PddlTask> symbolic, ViewOptions view,
                    const std::vector<int>& geometric_atoms);

  // The kinematic transfer plus settle of `action` (applicable in PDDL on `parent_bits`). Returns
  // the successor layout, or nullopt with `why` set when the result is physically unstable.
  virtual std::optional<Layout> Simulate(const Layout& parent,
                                         absl::Span<const uint64_t> parent_bits, ActionId action,
                                         Scratch& scratch, std::string* why) const = 0;
  // Sets the geometric atoms of `layout` in `bits` (already cleared of them).
  virtual absl::Status ReadGeometry(const Layout& layout, std::vector<uint64_t>& bits) const = 0;
  // The canonical (unsettled) layout realising `bits`; INVALID_ARGUMENT when impossible.
  virtual absl::StatusOr<Layout> CanonicalLayout(absl::Span<const uint64_t> bits) const = 0;
  virtual size_t NumBodies() const = 0;
  virtual const BodySpec* SpecOf(int body) const = 0;
  // The bodies to draw and the default camera.
  virtual void BuildScene(const Layout& layout, std::vector<render3d::Instance>& scene) const = 0;
  virtual render3d::Camera DefaultCamera() const = 0;

  // The initial scene's settle order: groups of bodies, each group settled on the groups before
  // it, which are held in place (see SettleOn). Default: every body not held, in one group.
  virtual std::vector<std::vector<int>> InitialSettleGroups(const Layout& layout) const;
  // The bodies not held, grouped by height level (z / level_height, rounded), bottom up: a
  // stack's initial settle, built the way the skills build it, one level on the one below.
  static std::vector<std::vector<int>> GroupsByLevel(const Layout& layout, float level_height);

  // Settles `bodies` and applies the stability limits to the dynamic ones; nullopt (with `why`)
  // when unstable.
  std::optional<std::vector<BodyPose>> SettleStable(Scratch& scratch,
                                                    const std::vector<SimBody>& bodies,
                                                    std::string* why) const;
  // Settles the bodies `moving` of `layout` on the bodies `resting`, which are held in place:
  // they are at rest under their load and the action does not touch them, so they only serve
  // as supports and obstacles (whether a stack bears the new load is the world's own check,
  // e.g. the blocks' balance test). Applies the stability limits to `moving` and writes their
  // settled poses into `layout`; false, with `why`, when unstable.
  bool SettleOn(Layout& layout, const std::vector<int>& moving, const std::vector<int>& resting,
                Scratch& scratch, std::string* why) const;
  // Static scenery (statics_) followed by the listed bodies at their layout poses.
  std::vector<SimBody> Bodies(const Layout& layout, const std::vector<int>& which) const;
  // Writes settled poses (the result of settling Bodies(layout, which)) back into `layout`.
  void Place(const std::vector<int>& which, const std::vector<BodyPose>& settled,
             Layout& layout) const;
  void SetBit(std::vector<uint64_t>& bits, int atom) const {
    if (atom >= 0) bits[atom >> 6] |= uint64_t{1} << (atom & 63);
  }
  bool HasBit(absl::Span<const uint64_t> bits, int atom) const {
    return atom >= 0 && TestBit(bits, static_cast<AtomId>(atom));
  }
  // Atom id or -1.
  int AtomIdOf(absl::string_view predicate, std::vector<std::string> args) const;

  std::shared_ptr<const PddlTask> symbolic_;
  TaskInfo info_;
  ViewOptions view_;
  SettleParams settle_;
  StabilityLimits limits_;
  ScratchPool pool_;
  std::vector<SimBody> statics_;  // fixed scenery loaded into every settle (mass 0)

 private:
  std::vector<uint64_t> geometric_mask_;
};

// A shaded RGB colour for an object: the colour in its name ("red", "blue_disk2"), else the
// categorical palette entry `index`.
render3d::Rgb ObjectColour(absl::string_view name, size_t index);

}  // namespace symbolizer::sim::bullet

#endif  // SYMBOLIZER_SIM_BULLET_PHYSICS_TASK_H_

// The physics core shared by the Bullet and kitchen worlds: quantised body poses, the state
// snapshot codec, and a scratch Bullet world that is rebuilt from a pose list on every call.
//
// Why rebuild: Bullet 3.24 (Debian) is not thread-safe inside one world, and restoring poses into
// a live world is not bit-exact (cached contacts and warm-start impulses leak history). Loading
// the bodies in canonical order into an emptied world (broadphase pool and solver seed reset) is
// bit-identical whether the scratch world is fresh, reused, or on another thread (SIM.md §4.4).
// Scratch worlds live in a pool owned by the compiled task; a call leases one, so no Bullet state
// is ever shared between threads.
#ifndef SYMBOLIZER_SIM_BULLET_PHYSICS_H_
#define SYMBOLIZER_SIM_BULLET_PHYSICS_H_

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "absl/types/span.h"

class btCollisionShape;

namespace symbolizer::sim::bullet {

// Positions are stored in units of 0.1 mm and quaternion components in units of 1e-4, so that a
// stored state reloads to exactly the same floats (SIM.md §4.4, step 5).
inline constexpr float kPositionQuantum = 1e-4f;
inline constexpr float kRotationQuantum = 1e-4f;

struct BodyPose {
  std::array<float, 3> position = {0, 0, 0};
  std::array<float, 4> rotation = {0, 0, 0, 1};  // x, y, z, w

  // Rounds to the storage quanta (and renormalises the quaternion).
  BodyPose Quantised() const;
  // Angle between the body's z axis and the world's, in degrees.
  float TiltDegrees() const;
  // Rotation about z, in radians.
  float Yaw() const;
  friend bool operator==(const BodyPose&, const BodyPose&) = default;
};

// The physical part of a state: one pose per movable body (object order) and the held body.
struct Layout {
  int held = -1;                // body index in the gripper, -1 when the hand is empty
  std::vector<BodyPose> poses;  // the held body's pose is meaningless and stored as identity
  std::vector<int32_t> extra;   // world-specific discrete values (kitchen: lid placements)
  friend bool operator==(const Layout&, const Layout&) = default;
};

// Compact, versioned byte encoding of a Layout (poses quantised). Decode returns
// INVALID_ARGUMENT for truncated or foreign bytes, or a body count other than `num_bodies`.
std::string EncodeLayout(const Layout& layout);
absl::StatusOr<Layout> DecodeLayout(absl::string_view bytes, size_t num_bodies);

// How a body behaves in the scratch world. Shapes are owned by the compiled task and only read.
struct BodySpec {
  const btCollisionShape* shape = nullptr;
  float mass = 0.1f;         // 0: static
  bool tilt_locked = false;  // only translation and yaw (Hanoi disks, SIM.md §4.4)
  float friction = 0.6f;
};

struct SimBody {
  const BodySpec* spec = nullptr;
  BodyPose pose;
  // Held in place for this settle (loaded as a static body): a body at rest under its load that
  // the action does not touch. Its pose is returned unchanged.
  bool fixed = false;
  // Initial linear velocity (m/s) of a dynamic body: an impulse (momentum / mass) applied as the
  // settle starts, e.g. a block knocked off its tower.
  std::array<float, 3> velocity = {0, 0, 0};
  bool dynamic() const { return !fixed && spec->mass > 0; }
};

struct SettleParams {
  float dt = 1.0f / 240.0f;   // fixed step; stepSimulation(dt, 0) keeps no time accumulator
  int max_steps = 480;        // give up (unstable) after two simulated seconds
  int rest_steps = 8;         // consecutive quiet steps that count as "at rest"
  float rest_speed = 0.002f;  // m/s, linear and angular (scaled by `rest_radius`)
  float rest_radius = 0.03f;  // m, converts angular speed into a surface speed
  // Settled bodies tilted less than this are stored exactly upright (yaw only): micro-tilts from
  // contact noise would otherwise make the next settle rock on an edge.
  float snap_upright_deg = 1.0f;
  // Sequential-impulse iterations: min + per_body * dynamic bodies, capped. Bodies held in
  // place (SimBody::fixed) do not count.
  int min_solver_iterations = 10;
  int solver_iterations_per_body = 4;
  int max_solver_iterations = 60;
};

struct SettleResult {
  std::vector<BodyPose> poses;  // quantised, in input order (statics included, unchanged)
  int steps = 0;
  bool at_rest = false;
};

// One Bullet world, reused by one thread at a time. Not copyable.
class Scratch {
 public:
  Scratch();
  ~Scratch();
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

  // Loads `bodies` (canonical order) above a ground plane at z = 0 and steps until every dynamic
  // body is at rest or `max_steps` have run. The world is emptied again before returning.
  SettleResult Settle(absl::Span<const SimBody> bodies, const SettleParams& params);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A free list of scratch worlds. Lease() hands one out (creating it when none is free) and the
// lease returns it on destruction. Thread-safe.
class ScratchPool {
 public:
  class Lease {
   public:
    Lease(const ScratchPool* pool, std::unique_ptr<Scratch> scratch)
        : pool_(pool), scratch_(std::move(scratch)) {}
    Lease(Lease&&) = default;
    ~Lease() {
      if (scratch_ != nullptr) pool_->Return(std::move(scratch_));
    }
    Scratch& operator*() { return *scratch_; }
    Scratch* operator->() { return scratch_.get(); }

   private:
    const ScratchPool* pool_;
    std::unique_ptr<Scratch> scratch_;
  };

  Lease Get() const;

 private:
  void Return(std::unique_ptr<Scratch> scratch) const;
  mutable absl::Mutex mu_;
  mutable std::vector<std::unique_ptr<Scratch>> free_ ABSL_GUARDED_BY(mu_);
};

// Largest displacement (m) and largest tilt (deg) between two pose lists of equal length.
float MaxDisplacement(absl::Span<const BodyPose> a, absl::Span<const BodyPose> b);

}  // namespace symbolizer::sim::bullet

#endif  // SYMBOLIZER_SIM_BULLET_PHYSICS_H_

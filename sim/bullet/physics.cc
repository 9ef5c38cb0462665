#include "sim/bullet/physics.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>

#include "absl/strings/str_cat.h"
#include "btBulletDynamicsCommon.h"

namespace symbolizer::sim::bullet {
namespace {

constexpr char kMagic[4] = {'S', 'Y', 'P', '1'};

int32_t Quantise(float v, float quantum) {
  return static_cast<int32_t>(std::lround(static_cast<double>(v) / quantum));
}

void PutI32(std::string& out, int32_t v) {
  uint32_t u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((u >> (8 * i)) & 0xff));
}

int32_t GetI32(const char* p) {
  uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= static_cast<uint32_t>(static_cast<uint8_t>(p[i])) << (8 * i);
  return static_cast<int32_t>(u);
}

}  // namespace

BodyPose BodyPose::Quantised() const {
  BodyPose q;
  for (int i = 0; i < 3; ++i)
    q.position[i] = Quantise(position[i], kPositionQuantum) * kPositionQuantum;
  double n = 0;
  for (float c : rotation) n += static_cast<double>(c) * c;
  n = n > 0 ? std::sqrt(n) : 1.0;
  std::array<int32_t, 4> r;
  for (int i = 0; i < 4; ++i)
    r[i] = Quantise(static_cast<float>(rotation[i] / n), kRotationQuantum);
  // A canonical sign (w >= 0) so q and -q store alike.
  if (r[3] < 0 || (r[3] == 0 && (r[2] < 0 || (r[2] == 0 && r[1] < 0)))) {
    for (auto& c : r) c = -c;
  }
  for (int i = 0; i < 4; ++i) q.rotation[i] = r[i] * kRotationQuantum;
  return q;
}

float BodyPose::TiltDegrees() const {
  const auto& q = rotation;
  double n2 = static_cast<double>(q[0]) * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (n2 <= 0) return 0;
  // z component of the rotated z axis: 1 - 2 (x^2 + y^2) for a unit quaternion.
  double cz =
      1.0 - 2.0 * (static_cast<double>(q[0]) * q[0] + static_cast<double>(q[1]) * q[1]) / n2;
  cz = std::clamp(cz, -1.0, 1.0);
  return static_cast<float>(std::acos(cz) * 180.0 / M_PI);
}

float BodyPose::Yaw() const {
  const auto& q = rotation;
  return static_cast<float>(
      std::atan2(2.0 * (q[3] * q[2] + q[0] * q[1]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2])));
}

std::string EncodeLayout(const Layout& layout) {
  std::string out(kMagic, sizeof(kMagic));
  PutI32(out, layout.held);
  PutI32(out, static_cast<int32_t>(layout.poses.size()));
  PutI32(out, static_cast<int32_t>(layout.extra.size()));
  for (size_t i = 0; i < layout.poses.size(); ++i) {
    BodyPose p = static_cast<int>(i) == layout.held ? BodyPose{} : layout.poses[i];
    for (float v : p.position) PutI32(out, Quantise(v, kPositionQuantum));
    for (float v : p.rotation) PutI32(out, Quantise(v, kRotationQuantum));
  }
  for (int32_t v : layout.extra) PutI32(out, v);
  return out;
}

absl::StatusOr<Layout> DecodeLayout(absl::string_view bytes, size_t num_bodies) {
  constexpr size_t kHeader = sizeof(kMagic) + 12;
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return absl::InvalidArgumentError("state snapshot is not a physics layout (bad header)");
  }
  const char* p = bytes.data() + sizeof(kMagic);
  Layout layout;
  layout.held = GetI32(p);
  int32_t n = GetI32(p + 4), extra = GetI32(p + 8);
  if (n < 0 || static_cast<size_t>(n) != num_bodies || extra < 0 || extra > 4096) {
    return absl::InvalidArgumentError(absl::StrCat("state snapshot has ", n, " bodies and ", extra,
                                                   " extras; the task has ", num_bodies,
                                                   " bodies"));
  }
  if (bytes.size() != kHeader + static_cast<size_t>(n) * 28 + static_cast<size_t>(extra) * 4) {
    return absl::InvalidArgumentError("state snapshot has the wrong length");
  }
  if (layout.held < -1 || layout.held >= n) {
    return absl::InvalidArgumentError("state snapshot names a held body out of range");
  }
  p += 12;
  layout.poses.resize(n);
  for (int i = 0; i < n; ++i) {
    BodyPose& b = layout.poses[i];
    for (int k = 0; k < 3; ++k, p += 4) b.position[k] = GetI32(p) * kPositionQuantum;
    for (int k = 0; k < 4; ++k, p += 4) b.rotation[k] = GetI32(p) * kRotationQuantum;
    if (b.rotation == std::array<float, 4>{0, 0, 0, 0}) {
      return absl::InvalidArgumentError("state snapshot has a zero quaternion");
    }
  }
  for (int i = 0; i < extra; ++i, p += 4) layout.extra.push_back(GetI32(p));
  return layout;
}

float MaxDisplacement(absl::Span<const BodyPose> a, absl::Span<const BodyPose> b) {
  float worst = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    float d2 = 0;
    for (int k = 0; k < 3; ++k) {
      float d = a[i].position[k] - b[i].position[k];
      d2 += d * d;
    }
    worst = std::max(worst, std::sqrt(d2));
  }
  return worst;
}

struct Scratch::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btStaticPlaneShape ground_shape{btVector3(0, 0, 1), 0};
  std::deque<btRigidBody> bodies;  // deque: btRigidBody is neither movable nor cheap to copy

  Impl() { world.setGravity(btVector3(0, 0, -9.81f)); }
};

Scratch::Scratch() : impl_(std::make_unique<Impl>()) {}
Scratch::~Scratch() = default;

SettleResult Scratch::Settle(absl::Span<const SimBody> bodies, const SettleParams& params) {
  Impl& s = *impl_;
  // Canonical load: emptied broadphase (ids restart at 0), solver seed reset, bodies added in
  // input order, ground first.
  s.broadphase.resetPool(&s.dispatcher);
  s.solver.reset();
  // Tall stacks need more solver iterations to stand (10 let a 6-block tower jitter for 370
  // steps and an 8-block tower fall; 4 per body, up to the cap, kept 16-block towers standing).
  int dynamic = 0;
  for (const SimBody& b : bodies) dynamic += b.dynamic();
  s.world.getSolverInfo().m_numIterations =
      std::clamp(params.min_solver_iterations + params.solver_iterations_per_body * dynamic,
                 params.min_solver_iterations, params.max_solver_iterations);
  {
    btRigidBody::btRigidBodyConstructionInfo ground(0, nullptr, &s.ground_shape);
    ground.m_friction = 0.6f;
    s.bodies.emplace_back(ground);
    s.world.addRigidBody(&s.bodies.back());
  }
  for (const SimBody& b : bodies) {
    // Bullet's API is not const-correct; shapes are only read during simulation.
    auto* shape = const_cast<btCollisionShape*>(b.spec->shape);
    const float mass = b.dynamic() ? b.spec->mass : 0.0f;
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
    info.m_startWorldTransform.setOrigin(
        btVector3(b.pose.position[0], b.pose.position[1], b.pose.position[2]));
    info.m_startWorldTransform.setRotation(btQuaternion(b.pose.rotation[0], b.pose.rotation[1],
                                                        b.pose.rotation[2], b.pose.rotation[3]));
    info.m_friction = b.spec->friction;
    info.m_restitution = 0;
    info.m_linearDamping = 0.05f;
    info.m_angularDamping = 0.1f;
    s.bodies.emplace_back(info);
    btRigidBody& rb = s.bodies.back();
    if (b.spec->tilt_locked) rb.setAngularFactor(btVector3(0, 0, 1));
    if (mass > 0) {
      rb.setActivationState(DISABLE_DEACTIVATION);
      rb.setLinearVelocity(btVector3(b.velocity[0], b.velocity[1], b.velocity[2]));
    }
    s.world.addRigidBody(&rb);
  }
  SettleResult result;
  int quiet = 0;
  const float rest2 = params.rest_speed * params.rest_speed;
  const float ang_scale2 = params.rest_radius * params.rest_radius;
  while (result.steps < params.max_steps) {
    s.world.stepSimulation(params.dt, 0);
    ++result.steps;
    bool moving = false;
    for (size_t i = 1; i < s.bodies.size() && !moving; ++i) {
      const btRigidBody& rb = s.bodies[i];
      if (rb.getInvMass() == 0) continue;
      if (rb.getLinearVelocity().length2() > rest2 ||
          rb.getAngularVelocity().length2() * ang_scale2 > rest2) {
        moving = true;
      }
    }
    quiet = moving ? 0 : quiet + 1;
    if (quiet >= params.rest_steps) {
      result.at_rest = true;
      break;
    }
  }
  result.poses.reserve(bodies.size());
  for (size_t i = 1; i < s.bodies.size(); ++i) {
    if (bodies[i - 1].fixed) {
      result.poses.push_back(bodies[i - 1].pose);
      continue;
    }
    const btTransform& t = s.bodies[i].getWorldTransform();
    BodyPose p;
    p.position = {static_cast<float>(t.getOrigin().x()), static_cast<float>(t.getOrigin().y()),
                  static_cast<float>(t.getOrigin().z())};
    btQuaternion q = t.getRotation();
    p.rotation = {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()),
                  static_cast<float>(q.w())};
    if (p.TiltDegrees() < params.snap_upright_deg) {
      float half_yaw = 0.5f * p.Yaw();
      p.rotation = {0, 0, std::sin(half_yaw), std::cos(half_yaw)};
    }
    result.poses.push_back(p.Quantised());
  }
  // Empty the world again (reverse order) so the next load starts from nothing.
  for (size_t i = s.bodies.size(); i-- > 0;) s.world.removeRigidBody(&s.bodies[i]);
  s.bodies.clear();
  return result;
}

ScratchPool::Lease ScratchPool::Get() const {
  absl::MutexLock lock(&mu_);
  if (free_.empty()) return Lease(this, std::make_unique<Scratch>());
  std::unique_ptr<Scratch> s = std::move(free_.back());
  free_.pop_back();
  return Lease(this, std::move(s));
}

void ScratchPool::Return(std::unique_ptr<Scratch> scratch) const {
  absl::MutexLock lock(&mu_);
  free_.push_back(std::move(scratch));
}

}  // namespace symbolizer::sim::bullet

// The physics core: snapshot codec, settling, and bit-identical results across fresh, reused and
// concurrent scratch worlds.
#include "sim/bullet/physics.h"

#include <thread>

#include "btBulletDynamicsCommon.h"
#include "gtest/gtest.h"

namespace symbolizer::sim::bullet {
namespace {

class PhysicsTest : public ::testing::Test {
 protected:
  btBoxShape box_{btVector3(0.025f, 0.025f, 0.025f)};
  BodySpec spec_{&box_, 0.1f, false, 0.6f};

  std::vector<SimBody> Tower(int n, float offset_per_level, float gap) {
    std::vector<SimBody> bodies;
    for (int i = 0; i < n; ++i) {
      SimBody b{&spec_, {}};
      b.pose.position = {offset_per_level * i, 0, 0.025f + (0.05f + gap) * i};
      bodies.push_back(b);
    }
    return bodies;
  }
};

TEST_F(PhysicsTest, LayoutRoundTripsThroughBytes) {
  Layout l;
  l.held = 1;
  l.poses.resize(3);
  l.poses[0].position = {0.01234f, -0.5f, 0.025f};
  l.poses[2].rotation = {0, 0, 0.3826834f, 0.9238795f};
  l.extra = {7, -1};
  std::string bytes = EncodeLayout(l);
  absl::StatusOr<Layout> back = DecodeLayout(bytes, 3);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->held, 1);
  EXPECT_EQ(back->extra, l.extra);
  EXPECT_NEAR(back->poses[0].position[0], 0.0123f, 1e-6);
  EXPECT_NEAR(back->poses[2].rotation[2], 0.3827f, 1e-6);
  // Stable under re-encoding: a stored state reloads to exactly the same bytes.
  EXPECT_EQ(EncodeLayout(*back), bytes);
}

TEST_F(PhysicsTest, DecodeRejectsForeignBytes) {
  EXPECT_FALSE(DecodeLayout("", 1).ok());
  EXPECT_FALSE(DecodeLayout("garbage-bytes-here!", 1).ok());
  Layout l;
  l.poses.resize(2);
  std::string bytes = EncodeLayout(l);
  EXPECT_FALSE(DecodeLayout(bytes, 3).ok());                              // wrong body count
  EXPECT_FALSE(DecodeLayout(bytes.substr(0, bytes.size() - 1), 2).ok());  // truncated
  EXPECT_TRUE(DecodeLayout(bytes, 2).ok());
}

TEST_F(PhysicsTest, CentredTowerSettlesInPlace) {
  Scratch scratch;
  SettleResult r = scratch.Settle(Tower(3, 0, 0.001f), SettleParams{});
  ASSERT_TRUE(r.at_rest);
  ASSERT_EQ(r.poses.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.poses[i].position[2], 0.025f + 0.05f * i, 0.0015f) << i;
    EXPECT_LT(r.poses[i].TiltDegrees(), 1.0f);
  }
  EXPECT_LT(r.steps, 120);
}

TEST_F(PhysicsTest, TallNoisyTowerStands) {
  // Ten blocks with sub-millimetre offsets and small yaws, as settled states leave them: stands
  // only with enough solver iterations (10 iterations let it collapse).
  std::vector<SimBody> tower;
  for (int i = 0; i < 10; ++i) {
    SimBody b{&spec_, {}};
    b.pose.position = {0.0003f * (i % 3), 0, 0.025f + 0.05f * i + (i == 9 ? 0.001f : 0)};
    b.pose.rotation = {0, 0, 0.001f * (i % 2), 1};
    b.pose = b.pose.Quantised();
    tower.push_back(b);
  }
  Scratch scratch;
  SettleResult r = scratch.Settle(tower, SettleParams{});
  ASSERT_TRUE(r.at_rest);
  EXPECT_NEAR(r.poses.back().position[2], 0.025f + 0.05f * 9, 0.002f);
}

TEST_F(PhysicsTest, LeaningTowerFalls) {
  Scratch scratch;
  std::vector<SimBody> tower = Tower(3, 0.02f, 0.001f);  // top two blocks' centre of mass overhangs
  std::vector<BodyPose> before;
  for (const SimBody& b : tower) before.push_back(b.pose);
  SettleResult r = scratch.Settle(tower, SettleParams{});
  EXPECT_GT(MaxDisplacement(before, r.poses), 0.005f);
}

TEST_F(PhysicsTest, ReusedFreshAndConcurrentScratchAgreeBitForBit) {
  std::vector<SimBody> tower = Tower(4, 0.004f, 0.001f);
  Scratch fresh;
  SettleResult want = fresh.Settle(tower, SettleParams{});
  Scratch reused;
  reused.Settle(Tower(3, 0.02f, 0.001f), SettleParams{});  // history: a falling tower
  reused.Settle(tower, SettleParams{});
  SettleResult again = reused.Settle(tower, SettleParams{});
  EXPECT_EQ(again.poses, want.poses);
  EXPECT_EQ(again.steps, want.steps);

  ScratchPool pool;
  std::vector<std::vector<BodyPose>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < 20; ++k) {
        auto lease = pool.Get();
        got[t] = lease->Settle(tower, SettleParams{}).poses;
        if (got[t] != want.poses) return;
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(got[t], want.poses) << "thread " << t;
}

}  // namespace
}  // namespace symbolizer::sim::bullet

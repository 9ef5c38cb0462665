// The kitchen world: examples solvable by BFS over Expand, read-back vs. PDDL on random walks,
// unrealisable scenes, rendering.
#include "sim/kitchen/kitchen_world.h"

#include <deque>
#include <random>

#include "absl/container/flat_hash_set.h"
#include "core/image/image_codec.h"
#include "core/util/file_io.h"
#include "gtest/gtest.h"

namespace symbolizer::sim::kitchen {
namespace {

using bullet::PhysicsTask;

std::shared_ptr<const PhysicsTask> Compile(const TaskSpec& spec) {
  auto t = CompileKitchen(spec);
  EXPECT_TRUE(t.ok()) << t.status();
  return t.ok() ? *t : nullptr;
}

// Shortest plan length by BFS over the world's Expand (deduplicating atoms), or -1.
int BfsPlanLength(const PhysicsTask& t, int max_nodes) {
  struct Node {
    State s;
    int depth;
  };
  std::deque<Node> open = {{t.info().initial, 0}};
  absl::flat_hash_set<std::vector<uint64_t>> seen = {t.info().initial.bits};
  ExpandResult out;
  while (!open.empty() && static_cast<int>(seen.size()) < max_nodes) {
    Node n = std::move(open.front());
    open.pop_front();
    if (t.info().IsGoal(n.s.view())) return n.depth;
    StateView v = n.s.view();
    if (!t.Expand({&v, 1}, out).ok()) return -2;
    for (size_t j = 0; j < out.num_successors(); ++j) {
      StateView s = out.successor(j);
      std::vector<uint64_t> key(s.bits.begin(), s.bits.end());
      if (!seen.insert(key).second) continue;
      open.push_back({State(s), n.depth + 1});
    }
  }
  return -1;
}

TEST(KitchenWorldTest, ExamplesAreSolvable) {
  std::vector<TaskSpec> examples = KitchenExamples();
  ASSERT_EQ(examples.size(), 3u);
  std::vector<int> got;
  for (const TaskSpec& spec : examples) {
    auto t = Compile(spec);
    ASSERT_NE(t, nullptr);
    got.push_back(BfsPlanLength(*t, 20000));
  }
  EXPECT_EQ(got[0], 1);  // (open braiserlid braiser)
  EXPECT_EQ(got[1], 2);  // (pick carrot counter) (place-in carrot pot)
  // open braiser (holding lid), place lid, pick-from potato, place potato stove, pick tomato,
  // place-in tomato braiser, pick lid, close: 8.
  EXPECT_EQ(got[2], 8);
}

TEST(KitchenWorldTest, RandomWalkReadBackEqualsPddl) {
  auto t = Compile(KitchenExamples()[2]);
  ASSERT_NE(t, nullptr);
  std::mt19937 rng(21);
  State s = t->info().initial;
  ExpandResult phys, sym;
  for (int k = 0; k < 150; ++k) {
    StateView v = s.view();
    ASSERT_TRUE(t->Expand({&v, 1}, phys).ok());
    StateView b{s.bits, {}};
    ASSERT_TRUE(t->symbolic().Expand({&b, 1}, sym).ok());
    ASSERT_EQ(phys.action, sym.action) << "step " << k;
    ASSERT_EQ(phys.bits, sym.bits) << "step " << k;
    s = State(phys.successor(rng() % phys.num_successors()));
    ASSERT_EQ(t->GroundTruth(s.view()), t->info().AtomsOf(s.view()));
  }
}

TEST(KitchenWorldTest, RejectsScenesItCannotBuild) {
  struct Case {
    std::string init, needle;
  };
  const std::vector<Case> cases = {
      {"(handempty) (closed braiser) (open pot) (on carrot counter) (in carrot pot)", "at once"},
      {"(handempty) (open braiser) (open pot) (on carrot counter)", "braiserlid is nowhere"},
      {"(handempty) (closed braiser) (on braiserlid counter) (open pot) (on carrot counter)",
       "at once"},
      {"(handempty) (closed braiser) (closed pot) (on carrot counter)", "no lid"},
      {"(handempty) (closed braiser) (open pot) (holding carrot)", "handempty"},
      {"(handempty) (closed braiser) (on carrot counter)", "pot must be either open or closed"},
  };
  for (const Case& c : cases) {
    std::string problem =
        "(define (problem k) (:domain kitchen) (:objects counter stove - surface braiser pot - "
        "vessel"
        " braiserlid - lid carrot - food) (:init (lidof braiserlid braiser) " +
        c.init + ") (:goal (in carrot pot)))";
    auto t = CompileKitchen(TaskSpec{"kitchen", "", problem, "{}"});
    ASSERT_FALSE(t.ok()) << c.init;
    EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(t.status().message().find(c.needle), std::string::npos)
        << c.init << " -> " << t.status().message();
  }
}

TEST(KitchenWorldTest, RendersTheKitchen) {
  auto t = Compile(KitchenExamples()[0]);
  ASSERT_NE(t, nullptr);
  auto obs = t->Render(t->info().initial.view(), RenderOptions{});
  ASSERT_TRUE(obs.ok()) << obs.status();
  EXPECT_EQ(obs->mime_type, "image/png");
  ASSERT_TRUE(obs->truth.has_value());
  ASSERT_EQ(image::DecodeImage(obs->image)->cols, 480);
  ASSERT_TRUE(
      WriteFile(std::string(SYMBOLIZER_BINARY_DIR) + "/kitchen_initial.png", obs->image).ok());
  // After opening the braiser the lid hangs under the gripper: the picture changes.
  auto open = t->info().FindAction(GroundAction{"open", {"braiserlid", "braiser"}});
  ASSERT_TRUE(open.has_value());
  auto next = t->Step(t->info().initial.view(), *open);
  ASSERT_TRUE(next.ok() && next->has_value());
  auto obs2 = t->Render((*next)->view(), RenderOptions{});
  ASSERT_TRUE(obs2.ok());
  EXPECT_NE(obs2->image, obs->image);
  ASSERT_TRUE(
      WriteFile(std::string(SYMBOLIZER_BINARY_DIR) + "/kitchen_open.png", obs2->image).ok());
}

}  // namespace
}  // namespace symbolizer::sim::kitchen

// bullet-blocks and bullet-hanoi: scenes from PDDL, read-back vs. the PDDL model on random
// walks, unrealisable scenes, instability, determinism across threads, planning by BFS, render.
#include "sim/bullet/bullet_worlds.h"

#include <deque>
#include <filesystem>
#include <random>
#include <thread>

#include "absl/container/flat_hash_map.h"
#include "core/image/image_codec.h"
#include "core/util/file_io.h"
#include "gtest/gtest.h"
#include "tests/testing/test_files.h"

namespace symbolizer::sim::bullet {
namespace {

std::shared_ptr<const PhysicsTask> Blocks(const std::string& problem,
                                          const std::string& options = "{}") {
  absl::StatusOr<std::shared_ptr<const PhysicsTask>> t =
      CompileBulletBlocks(TaskSpec{"bullet-blocks", "", problem, options});
  EXPECT_TRUE(t.ok()) << t.status();
  return t.ok() ? *t : nullptr;
}

std::shared_ptr<const PhysicsTask> Hanoi(const std::string& problem) {
  absl::StatusOr<std::shared_ptr<const PhysicsTask>> t =
      CompileBulletHanoi(TaskSpec{"bullet-hanoi", "", problem, "{}"});
  EXPECT_TRUE(t.ok()) << t.status();
  return t.ok() ? *t : nullptr;
}

ActionId Action(const PhysicsTask& t, const std::string& text) {
  absl::StatusOr<GroundAction> a = ParseGroundAction(text);
  EXPECT_TRUE(a.ok());
  std::optional<ActionId> id = t.info().FindAction(*a);
  EXPECT_TRUE(id.has_value()) << text;
  return id.value_or(0);
}

// Walks `steps` random legal actions; at every state the physics successors must be exactly the
// PDDL successors (same actions, same atoms) and the geometry must read back to the bits.
void RandomWalkAgrees(const PhysicsTask& t, int steps, uint32_t seed) {
  std::mt19937 rng(seed);
  State s = t.info().initial;
  const PddlTask& pddl = t.symbolic();
  ExpandResult phys, sym;
  for (int k = 0; k < steps; ++k) {
    StateView v = s.view();
    ASSERT_TRUE(t.Expand({&v, 1}, phys).ok());
    StateView bits_only{s.bits, {}};
    ASSERT_TRUE(pddl.Expand({&bits_only, 1}, sym).ok());
    if (phys.action != sym.action) {
      for (ActionId a : sym.action) {
        if (std::find(phys.action.begin(), phys.action.end(), a) == phys.action.end()) {
          ADD_FAILURE() << "physics rejects " << t.info().actions[a].ToString() << ": "
                        << t.Try(v, a)->detail;
        }
      }
    }
    ASSERT_EQ(phys.action, sym.action) << "step " << k;
    ASSERT_EQ(phys.bits, sym.bits) << "step " << k;
    ASSERT_EQ(phys.snapshots.size(), phys.num_successors());
    for (size_t j = 0; j < phys.num_successors(); ++j) {
      StateView succ = phys.successor(j);
      absl::StatusOr<Layout> layout = t.LayoutOf(succ);
      ASSERT_TRUE(layout.ok()) << layout.status();
      absl::StatusOr<std::vector<uint64_t>> back = t.ReadBack(*layout, succ.bits);
      ASSERT_TRUE(back.ok()) << back.status();
      EXPECT_TRUE(std::equal(back->begin(), back->end(), succ.bits.begin()));
    }
    ASSERT_GT(phys.num_successors(), 0u);
    size_t pick = std::uniform_int_distribution<size_t>(0, phys.num_successors() - 1)(rng);
    s = State(phys.successor(pick));
    EXPECT_EQ(t.GroundTruth(s.view()), t.info().AtomsOf(s.view()));
  }
}

TEST(BulletBlocksTest, InitialStateIsTheProblemsAtomsOnASettledLayout) {
  auto t = Blocks(BlocksProblem(5, 2));
  ASSERT_NE(t, nullptr);
  const State& init = t->info().initial;
  EXPECT_FALSE(init.snapshot.empty());
  EXPECT_EQ(t->GroundTruth(init.view()), t->info().AtomsOf(init.view()));
  absl::StatusOr<Layout> layout = t->LayoutOf(init.view());
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->held, -1);
  // Settled: resting within a fraction of a millimetre of the nominal heights.
  for (const BodyPose& p : layout->poses) {
    float level = (p.position[2] - 0.025f) / 0.05f;
    EXPECT_NEAR(level, std::round(level), 0.01f);
  }
}

// knock_block: the top block of a settled tower given a push; Bullet decides where it lands, and
// the initial state is read off the settled scene. A push too weak to dislodge it changes nothing.
TEST(BulletBlocksTest, KnockedBlockFallsByAPhysicsImpulse) {
  const std::string tower = R"((define (problem knock) (:domain blocks)
    (:objects red blue green - block)
    (:init (ontable green) (on blue green) (on red blue) (clear red) (handempty))
    (:goal (and (on green red)))))";
  auto still = Blocks(tower);
  auto knocked = Blocks(tower, R"({"knock_block": "red", "knock_speed": 0.8})");
  ASSERT_NE(still, nullptr);
  ASSERT_NE(knocked, nullptr);
  auto holds = [](const PhysicsTask& t, const std::string& atom) {
    std::optional<AtomId> id = t.info().FindAtom(*ParseAtom(atom));
    return id && TestBit(t.info().initial.bits, *id);
  };
  EXPECT_TRUE(holds(*still, "(on red blue)"));
  EXPECT_FALSE(holds(*knocked, "(on red blue)"));
  EXPECT_TRUE(holds(*knocked, "(ontable red)"));
  EXPECT_TRUE(holds(*knocked, "(clear blue)"));
  EXPECT_TRUE(holds(*knocked, "(on blue green)"));  // the push was the top block's alone
  // Where it landed: flown along +y off the tower (x unchanged), lying flat on the table.
  absl::StatusOr<Layout> before = still->LayoutOf(still->info().initial.view());
  absl::StatusOr<Layout> after = knocked->LayoutOf(knocked->info().initial.view());
  ASSERT_TRUE(before.ok() && after.ok());
  const BodyPose& red = after->poses[0];  // blocks in object order
  EXPECT_GT(red.position[1] - before->poses[0].position[1], 0.05f);
  EXPECT_NEAR(red.position[2], 0.025f, 0.003f);
  EXPECT_LT(red.TiltDegrees(), 10.0f);
  // The knocked scene is a scene like any other: its state steps and reads back.
  RandomWalkAgrees(*knocked, 10, 3);

  auto nudged = Blocks(tower, R"({"knock_block": "red", "knock_speed": 0.01})");
  ASSERT_NE(nudged, nullptr);
  EXPECT_TRUE(holds(*nudged, "(on red blue)"));
  absl::StatusOr<std::shared_ptr<const PhysicsTask>> unknown =
      CompileBulletBlocks(TaskSpec{"bullet-blocks", "", tower, R"({"knock_block": "purple"})"});
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(BulletBlocksTest, RandomWalkReadBackEqualsPddl) {
  auto t = Blocks(BlocksProblem(5, 2));
  ASSERT_NE(t, nullptr);
  RandomWalkAgrees(*t, 120, 7);
}

TEST(BulletBlocksTest, PddlgymProblemWithRobotAndActionLiterals) {
  std::string problem =
      ReadTestFile(std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/blocks/problem1.pddl");
  ASSERT_FALSE(problem.empty());
  auto t = Blocks(problem);
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t->symbolic().domain().FindPredicate("handfull"), nullptr);
  RandomWalkAgrees(*t, 40, 3);
}

TEST(BulletBlocksTest, RejectsScenesItCannotBuild) {
  struct Case {
    std::string init, needle;
  };
  const std::vector<Case> cases = {
      {"(on a b) (on a c) (ontable b) (ontable c) (clear a) (clear c) (handempty)", "at once"},
      {"(on a b) (on b a) (ontable c) (clear c) (handempty)", "cycle"},
      {"(on a c) (on b c) (ontable c) (clear a) (clear b) (handempty)", "cannot both be on"},
      {"(ontable a) (ontable b) (ontable c) (clear a) (clear b) (handempty)",
       "(clear c) is missing"},
      {"(on a b) (ontable b) (ontable c) (clear a) (clear b) (clear c) (handempty)",
       "(clear b) is stated"},
      {"(ontable a) (ontable b) (clear a) (clear b) (handempty)", "neither"},
      {"(holding a) (holding b) (ontable c) (clear c) (handfull)", "hold both"},
      {"(ontable a) (ontable b) (ontable c) (clear a) (clear b) (clear c)", "handempty"},
  };
  for (const Case& c : cases) {
    std::string problem = "(define (problem p) (:domain blocks) (:objects a b c - block) (:init " +
                          c.init + ") (:goal (on a b)))";
    absl::StatusOr<std::shared_ptr<const PhysicsTask>> t =
        CompileBulletBlocks(TaskSpec{"bullet-blocks", "", problem, "{}"});
    ASSERT_FALSE(t.ok()) << c.init;
    EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(t.status().message().find(c.needle), std::string::npos)
        << c.init << " -> " << t.status().message();
  }
  EXPECT_FALSE(
      CompileBulletBlocks(TaskSpec{"bullet-blocks", "", BlocksProblem(3, 1), "{\"nope\": 1}"})
          .ok());
  EXPECT_FALSE(CompileBulletBlocks(TaskSpec{"bullet-blocks", "", BlocksProblem(3, 1), "[1"}).ok());
  EXPECT_FALSE(CompileBulletBlocks(TaskSpec{"bullet-blocks", "", "(define", "{}"}).ok());
}

TEST(BulletBlocksTest, SloppyStackingTopplesAndIsRejected) {
  // Each stacked block lands 2 cm (40% of its width) off its support's centre: a two-block
  // stack still stands, a third block's weight carries the top pair's centre of mass past the
  // edge and the tower falls.
  std::string problem =
      "(define (problem p) (:domain blocks) (:objects red blue green - block)"
      " (:init (ontable red) (ontable blue) (ontable green) (clear red) (clear blue) (clear green)"
      " (handempty)) (:goal (and (on green blue) (on blue red))))";
  auto t = Blocks(problem, R"({"place_offset": 0.02})");
  ASSERT_NE(t, nullptr);
  State s = t->info().initial;
  for (const char* a : {"(pick-up blue)", "(stack blue red)", "(pick-up green)"}) {
    absl::StatusOr<std::optional<State>> next = t->Step(s.view(), Action(*t, a));
    ASSERT_TRUE(next.ok() && next->has_value()) << a;
    s = **next;
  }
  ActionId topple = Action(*t, "(stack green blue)");
  absl::StatusOr<Trial> trial = t->Try(s.view(), topple);
  ASSERT_TRUE(trial.ok());
  EXPECT_EQ(trial->outcome, Outcome::kUnstable) << trial->detail;
  EXPECT_NE(trial->detail.find("2 block(s) from blue up would tip over the edge of red"),
            std::string::npos)
      << trial->detail;
  absl::StatusOr<std::optional<State>> next = t->Step(s.view(), topple);
  ASSERT_TRUE(next.ok());
  EXPECT_FALSE(next->has_value());
  // PDDL allows it, physics does not: Expand omits it but keeps the stable alternatives.
  EXPECT_TRUE(t->symbolic().Applicable(s.view(), topple));
  StateView v = s.view();
  ExpandResult out;
  ASSERT_TRUE(t->Expand({&v, 1}, out).ok());
  EXPECT_EQ(std::count(out.action.begin(), out.action.end(), topple), 0);
  EXPECT_GT(std::count(out.action.begin(), out.action.end(), Action(*t, "(put-down green)")), 0);

  // Without the offset the same stack stands.
  auto neat = Blocks(problem);
  State n = neat->info().initial;
  for (const char* a :
       {"(pick-up blue)", "(stack blue red)", "(pick-up green)", "(stack green blue)"}) {
    absl::StatusOr<std::optional<State>> step = neat->Step(n.view(), Action(*neat, a));
    ASSERT_TRUE(step.ok() && step->has_value())
        << a << " " << neat->Try(n.view(), Action(*neat, a))->detail;
    n = **step;
  }
  EXPECT_TRUE(neat->info().IsGoal(n.view()));
}

TEST(BulletBlocksTest, TallTowersStandAndTakeMoreBlocks) {
  // A 24-block tower and a loose block: the initial scene settles, and the 25th block stacks.
  std::string init = "(ontable b1)";
  std::string objects = "b1";
  for (int i = 2; i <= 24; ++i) {
    objects += " b" + std::to_string(i);
    init += " (on b" + std::to_string(i) + " b" + std::to_string(i - 1) + ")";
  }
  const std::string problem =
      "(define (problem tall) (:domain blocks) (:objects " + objects + " b25 - block) (:init " +
      init + " (ontable b25) (clear b24) (clear b25) (handempty)) (:goal (on b25 b24)))";
  auto t = Blocks(problem);
  ASSERT_NE(t, nullptr);
  State s = t->info().initial;
  for (const char* a : {"(pick-up b25)", "(stack b25 b24)"}) {
    absl::StatusOr<std::optional<State>> next = t->Step(s.view(), Action(*t, a));
    ASSERT_TRUE(next.ok() && next->has_value())
        << a << ": " << t->Try(s.view(), Action(*t, a))->detail;
    s = **next;
  }
  EXPECT_TRUE(t->info().IsGoal(s.view()));
  absl::StatusOr<Layout> layout = t->LayoutOf(s.view());
  ASSERT_TRUE(layout.ok());
  EXPECT_NEAR(layout->poses[24].position[2], 0.025f + 24 * 0.05f, 0.001f);
  EXPECT_LT(layout->poses[24].TiltDegrees(), 1.0f);
}

TEST(BulletBlocksTest, FortyBlockRandomWalkReadBackEqualsPddl) {
  auto t = Blocks(BlocksProblem(40, 2));  // two towers of 20
  ASSERT_NE(t, nullptr);
  RandomWalkAgrees(*t, 40, 11);
}

TEST(BulletHanoiTest, FifteenDisksWalkAndTwentyFiveAreRefused) {
  auto t = Hanoi(HanoiProblem(15));
  ASSERT_NE(t, nullptr);
  RandomWalkAgrees(*t, 40, 5);
  absl::StatusOr<std::shared_ptr<const PhysicsTask>> big =
      CompileBulletHanoi(TaskSpec{"bullet-hanoi", "", HanoiProblem(25), "{}"});
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.status().message().find("at most 24 disks"), std::string::npos) << big.status();
}

TEST(BulletBlocksTest, BfsOverExpandSolvesFourBlocks) {
  auto t = Blocks(BlocksProblem(4, 3));
  ASSERT_NE(t, nullptr);
  // Breadth-first search over the physics world's Expand, deduplicating on atoms.
  struct Node {
    State state;
    int parent;
    ActionId action;
  };
  std::vector<Node> nodes = {{t->info().initial, -1, 0}};
  absl::flat_hash_map<std::vector<uint64_t>, int> seen = {{nodes[0].state.bits, 0}};
  std::deque<int> open = {0};
  int goal = -1;
  ExpandResult out;
  while (!open.empty() && goal < 0) {
    int i = open.front();
    open.pop_front();
    if (t->info().IsGoal(nodes[i].state.view())) {
      goal = i;
      break;
    }
    StateView v = nodes[i].state.view();
    ASSERT_TRUE(t->Expand({&v, 1}, out).ok());
    for (size_t j = 0; j < out.num_successors(); ++j) {
      StateView s = out.successor(j);
      std::vector<uint64_t> key(s.bits.begin(), s.bits.end());
      if (seen.contains(key)) continue;
      seen[key] = nodes.size();
      nodes.push_back({State(s), i, out.action[j]});
      open.push_back(nodes.size() - 1);
    }
  }
  ASSERT_GE(goal, 0);
  std::vector<ActionId> plan;
  for (int i = goal; nodes[i].parent >= 0; i = nodes[i].parent) plan.push_back(nodes[i].action);
  std::reverse(plan.begin(), plan.end());
  // Initial towers: (red yellow) (blue) (green); goal red/blue/green/yellow bottom-up reversed:
  // unstack yellow, put it down, then build green on yellow, blue on green, red on blue: 8 steps.
  EXPECT_EQ(plan.size(), 8u);
  // Replaying the plan with Step reaches the goal; the symbolic model agrees at every step.
  State s = t->info().initial;
  for (ActionId a : plan) {
    absl::StatusOr<std::optional<State>> next = t->Step(s.view(), a);
    ASSERT_TRUE(next.ok() && next->has_value());
    absl::StatusOr<std::optional<State>> sym = t->symbolic().Step(StateView{s.bits, {}}, a);
    ASSERT_TRUE(sym.ok() && sym->has_value());
    EXPECT_EQ((*next)->bits, (*sym)->bits);
    s = **next;
  }
  EXPECT_TRUE(t->info().IsGoal(s.view()));
}

TEST(BulletBlocksTest, DeterministicAcrossCallsAndThreads) {
  auto t = Blocks(BlocksProblem(6, 3));
  ASSERT_NE(t, nullptr);
  // A few states along a fixed walk.
  std::vector<State> states = {t->info().initial};
  std::mt19937 rng(11);
  ExpandResult out;
  for (int k = 0; k < 6; ++k) {
    StateView v = states.back().view();
    ASSERT_TRUE(t->Expand({&v, 1}, out).ok());
    states.push_back(State(out.successor(rng() % out.num_successors())));
  }
  std::vector<StateView> views;
  for (const State& s : states) views.push_back(s.view());
  ExpandResult want;
  ASSERT_TRUE(t->Expand(views, want).ok());
  std::vector<ExpandResult> got(4);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] {
      for (int r = 0; r < 3; ++r) ASSERT_TRUE(t->Expand(views, got[i]).ok());
    });
  }
  for (auto& th : threads) th.join();
  for (const ExpandResult& g : got) {
    EXPECT_EQ(g.action, want.action);
    EXPECT_EQ(g.bits, want.bits);
    EXPECT_EQ(g.snapshots, want.snapshots);
  }
  // Step gives the same bytes as Expand's successor, and the same twice.
  ActionId a = want.action[0];
  auto s1 = t->Step(views[0], a);
  auto s2 = t->Step(views[0], a);
  ASSERT_TRUE(s1.ok() && s1->has_value() && s2.ok());
  EXPECT_EQ(**s1, **s2);
  EXPECT_EQ((*s1)->snapshot, want.snapshots[0]);
}

TEST(BulletBlocksTest, MalformedStatesAndActionsAreInvalidArgument) {
  auto t = Blocks(BlocksProblem(3, 2));
  State s = t->info().initial;
  EXPECT_EQ(t->Step(s.view(), 100000).status().code(), absl::StatusCode::kInvalidArgument);
  State bad = s;
  bad.snapshot = "junk";
  EXPECT_EQ(t->Step(bad.view(), 0).status().code(), absl::StatusCode::kInvalidArgument);
  State wrong_words = s;
  wrong_words.bits.push_back(0);
  EXPECT_FALSE(t->Step(wrong_words.view(), 0).ok());
  // A snapshot that disagrees with the bits (bits of another state).
  StateView v = s.view();
  ExpandResult out;
  ASSERT_TRUE(t->Expand({&v, 1}, out).ok());
  State mixed(std::vector<uint64_t>(out.successor(0).bits.begin(), out.successor(0).bits.end()),
              s.snapshot);
  EXPECT_EQ(t->Step(mixed.view(), 0).status().code(), absl::StatusCode::kInvalidArgument);
  // Bits alone (no snapshot) are rebuilt into the canonical layout.
  State bits_only(s.bits, "");
  StateView bv = bits_only.view();
  ExpandResult from_bits;
  ASSERT_TRUE(t->Expand({&bv, 1}, from_bits).ok());
  EXPECT_EQ(from_bits.action, out.action);
  EXPECT_EQ(from_bits.bits, out.bits);
}

TEST(BulletBlocksTest, RendersPngAndJpegWithGroundTruth) {
  auto t = Blocks(BlocksProblem(5, 3));
  State s = t->info().initial;
  absl::StatusOr<Observation> png = t->Render(s.view(), RenderOptions{});
  ASSERT_TRUE(png.ok()) << png.status();
  EXPECT_EQ(png->mime_type, "image/png");
  ASSERT_TRUE(png->truth.has_value());
  EXPECT_EQ(png->truth->atoms, t->info().AtomsOf(s.view()));
  EXPECT_EQ(png->truth->goal, t->info().GoalAtoms());
  cv::Mat img = *image::DecodeImage(png->image);
  ASSERT_EQ(img.cols, 480);
  ASSERT_EQ(img.rows, 480);
  // The red block (named "red") is visible: some strongly red pixels.
  int red = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[2] > 150 && p[1] < 60 && p[0] < 60) ++red;
    }
  }
  EXPECT_GT(red, 100);
  ASSERT_TRUE(
      WriteFile(std::string(SYMBOLIZER_BINARY_DIR) + "/bullet_blocks_initial.png", png->image)
          .ok());
  absl::StatusOr<Observation> jpg = t->Render(s.view(), RenderOptions{320, 240, "jpeg"});
  ASSERT_TRUE(jpg.ok());
  EXPECT_EQ(jpg->mime_type, "image/jpeg");
  img = *image::DecodeImage(jpg->image);
  EXPECT_EQ(img.cols, 320);
  EXPECT_EQ(img.rows, 240);
  // Same state, same bytes.
  EXPECT_EQ(t->Render(s.view(), RenderOptions{})->image, png->image);
  // A configured camera changes the picture.
  auto top = Blocks(BlocksProblem(5, 3), R"({"camera": {"eye": [0, -0.01, 1.2], "fov": 50}})");
  EXPECT_NE(top->Render(top->info().initial.view(), RenderOptions{})->image, png->image);
  EXPECT_FALSE(t->Render(s.view(), RenderOptions{0, 0, "bmp"}).ok());
}

// Every PDDLGym train problem loads with its folder's domain file and walks in agreement with PDDL.
TEST(BulletWorldsTest, EveryPddlgymTrainProblemLoads) {
  const std::string root = std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/";
  int loaded = 0;
  for (const char* folder :
       {"blocks", "blocks_operator_actions", "blocks_medium", "hanoi", "hanoi_operator_actions"}) {
    const std::string domain = ReadTestFile(root + folder + ".pddl");
    ASSERT_FALSE(domain.empty()) << folder;
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(root + folder))
      files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const std::string& file : files) {
      const bool hanoi = std::string(folder).rfind("hanoi", 0) == 0;
      TaskSpec spec{hanoi ? "bullet-hanoi" : "bullet-blocks", domain, ReadTestFile(file), "{}"};
      absl::StatusOr<std::shared_ptr<const PhysicsTask>> t =
          hanoi ? CompileBulletHanoi(spec) : CompileBulletBlocks(spec);
      ASSERT_TRUE(t.ok()) << file << ": " << t.status();
      SCOPED_TRACE(file);
      RandomWalkAgrees(**t, 8, 2);
      ++loaded;
    }
  }
  EXPECT_GE(loaded, 20);
}

TEST(BulletHanoiTest, RandomWalkReadBackEqualsPddl) {
  auto t = Hanoi(HanoiProblem(4));
  ASSERT_NE(t, nullptr);
  RandomWalkAgrees(*t, 150, 5);
}

TEST(BulletHanoiTest, PddlgymProblemsCompileAndWalk) {
  for (const char* name : {"problem0.pddl", "problem1.pddl"}) {
    std::string problem =
        ReadTestFile(std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/hanoi/" + name);
    ASSERT_FALSE(problem.empty());
    std::string domain =
        ReadTestFile(std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/hanoi.pddl");
    absl::StatusOr<std::shared_ptr<const PhysicsTask>> t =
        CompileBulletHanoi(TaskSpec{"bullet-hanoi", domain, problem, "{}"});
    ASSERT_TRUE(t.ok()) << t.status();
    RandomWalkAgrees(**t, 30, 1);
  }
}

TEST(BulletHanoiTest, PddlgymProblemWithMoveLiteralsNeedsNoDomain) {
  std::string problem =
      ReadTestFile(std::string(SYMBOLIZER_SHARED_DIR) + "/data/pddlgym/hanoi/problem1.pddl");
  ASSERT_FALSE(problem.empty());
  absl::StatusOr<std::shared_ptr<const PhysicsTask>> t =
      CompileBulletHanoi(TaskSpec{"bullet-hanoi", "", problem, "{}"});
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_NE((*t)->symbolic().domain().FindPredicate("move"), nullptr);
  RandomWalkAgrees(**t, 30, 2);
}

TEST(BulletHanoiTest, RejectsScenesItCannotBuild) {
  auto make = [](const std::string& init) {
    return "(define (problem h) (:domain hanoi) (:objects p1 p2 p3 d1 d2) (:init (smaller p1 d1) "
           "(smaller p1 d2) (smaller p2 d1) (smaller p2 d2) (smaller p3 d1) (smaller p3 d2) "
           "(smaller d2 d1) " +
           init + ") (:goal (on d2 p3)))";
  };
  struct Case {
    std::string init, needle;
  };
  const std::vector<Case> cases = {
      {"(on d2 d1) (on d1 p1) (clear d2) (clear p2) (clear p3)", "smaller disk"},
      {"(on d2 p1) (on d2 p2) (on d1 d2) (clear d1) (clear p3)", "at once"},
      {"(on d2 p1) (clear d2) (clear p2) (clear p3) (clear d1)", "is on nothing"},
      {"(on d2 p1) (on d1 p1) (clear d1) (clear d2) (clear p2) (clear p3)", "cannot both be on"},
      {"(on d2 p1) (on d1 d2) (clear d1) (clear p3)", "(clear p2) is missing"},
  };
  for (const Case& c : cases) {
    auto t = CompileBulletHanoi(TaskSpec{"bullet-hanoi", "", make(c.init), "{}"});
    ASSERT_FALSE(t.ok()) << c.init;
    EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(t.status().message().find(c.needle), std::string::npos)
        << c.init << " -> " << t.status().message();
  }
  // Unordered disk sizes.
  auto t = CompileBulletHanoi(TaskSpec{"bullet-hanoi", "",
                                       "(define (problem h) (:domain hanoi) (:objects p1 d1 d2) "
                                       "(:init (smaller p1 d1) (smaller p1 d2)"
                                       " (on d1 p1) (on d2 d1) (clear d2)) (:goal (on d1 p1)))",
                                       "{}"});
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("order"), std::string::npos) << t.status().message();
}

TEST(BulletHanoiTest, SolvesThreeDisksAndRenders) {
  auto t = Hanoi(HanoiProblem(3));
  ASSERT_NE(t, nullptr);
  // The classic 7-move solution, disks d1 (smallest) .. d3 from peg1 to peg3.
  const char* plan[] = {"(move d1 d2 peg3)",   "(move d2 d3 peg2)", "(move d1 peg3 d2)",
                        "(move d3 peg1 peg3)", "(move d1 d2 peg1)", "(move d2 peg2 d3)",
                        "(move d1 peg1 d2)"};
  State s = t->info().initial;
  for (const char* a : plan) {
    absl::StatusOr<std::optional<State>> next = t->Step(s.view(), Action(*t, a));
    ASSERT_TRUE(next.ok() && next->has_value()) << a;
    s = **next;
    absl::StatusOr<Layout> l = t->LayoutOf(s.view());
    ASSERT_TRUE(l.ok());
    for (const BodyPose& p : l->poses) EXPECT_LT(p.TiltDegrees(), 0.5f);
  }
  EXPECT_TRUE(t->info().IsGoal(s.view()));
  absl::StatusOr<Observation> obs = t->Render(s.view(), RenderOptions{});
  ASSERT_TRUE(obs.ok());
  EXPECT_EQ(image::DecodeImage(obs->image)->cols, 480);
  ASSERT_TRUE(
      WriteFile(std::string(SYMBOLIZER_BINARY_DIR) + "/bullet_hanoi_goal.png", obs->image).ok());
}

}  // namespace
}  // namespace symbolizer::sim::bullet

// sim::Simulator over a small counting world: the compiled-task cache (hits, LRU eviction,
// thread safety), error codes, and the deadline/cancel behaviour of its successor generator.
#include "sim/simulator.h"

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/numbers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/world/local_successor_generator.h"

namespace symbolizer::sim {
namespace {

// A line of `n` cells; atom i = (at ci). Actions: (move ci cj) for |i-j| = 1. The problem text
// is just n; "bad" is rejected. Compile calls are counted.
class LineTask : public WorldTask {
 public:
  explicit LineTask(int n) {
    info_.problem_name = "line";
    for (int i = 0; i < n; ++i) {
      info_.objects.push_back(Object{"c" + std::to_string(i), "object"});
      info_.atoms.push_back(Atom{"at", {"c" + std::to_string(i)}});
    }
    for (int i = 0; i < n; ++i) {
      for (int j : {i - 1, i + 1}) {
        if (j < 0 || j >= n) continue;
        info_.actions.push_back(
            GroundAction{"move", {"c" + std::to_string(i), "c" + std::to_string(j)}});
        from_.push_back(i);
        to_.push_back(j);
      }
    }
    info_.goal.push_back(GoalLiteral{static_cast<AtomId>(n - 1), true});
    info_.initial = State(info_.atoms.size());
    info_.initial.Set(0);
    info_.BuildIndex();
  }
  const TaskInfo& info() const override { return info_; }
  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) const override {
    out.Clear(info_.words_per_state());
    for (const StateView& s : states) {
      for (ActionId a = 0; a < info_.actions.size(); ++a) {
        if (!s.Has(from_[a])) continue;
        State next(s);
        next.Set(from_[a], false);
        next.Set(to_[a]);
        out.Add(a, next.bits);
      }
      out.EndParent();
    }
    return absl::OkStatus();
  }
  absl::StatusOr<std::optional<State>> Step(StateView s, ActionId a) const override {
    if (a >= info_.actions.size()) return absl::InvalidArgumentError("action");
    if (!s.Has(from_[a])) return std::optional<State>();
    State next(s);
    next.Set(from_[a], false);
    next.Set(to_[a]);
    return std::optional<State>(std::move(next));
  }
  absl::StatusOr<Observation> Render(StateView s, const RenderOptions&) const override {
    Observation o;
    o.text = "line";
    o.truth = ::symbolizer::GroundTruth{info_.objects, info_.AtomsOf(s), info_.GoalAtoms(), ""};
    return o;
  }

 private:
  TaskInfo info_;
  std::vector<AtomId> from_, to_;
};

class LineWorld : public World {
 public:
  explicit LineWorld(std::atomic<int>* compiles) : compiles_(compiles) {}
  absl::StatusOr<std::shared_ptr<const WorldTask>> DoCompile(const TaskSpec& spec, const Options&,
                                                             const CompileBudget&) const override {
    ++*compiles_;
    int n = 0;
    if (!absl::SimpleAtoi(spec.problem_pddl, &n) || n < 2 || n > 1000) {
      return absl::InvalidArgumentError("problem: not a line length");
    }
    return std::shared_ptr<const WorldTask>(std::make_shared<LineTask>(n));
  }

 private:
  std::atomic<int>* compiles_;
};

class SimulatorTest : public ::testing::Test {
 protected:
  SimulatorTest() {
    registry_.Register(WorldEntry{"line", "test line world",
                                  [this] { return std::make_unique<LineWorld>(&compiles_); },
                                  [] { return std::vector<TaskSpec>{}; }});
  }
  static TaskSpec Spec(int n) { return TaskSpec{"line", "", std::to_string(n), ""}; }

  std::atomic<int> compiles_{0};
  WorldRegistry registry_;
};

TEST_F(SimulatorTest, CachesCompiledTasks) {
  Simulator sim(registry_, 2);
  auto a = sim.Task(Spec(3));
  ASSERT_TRUE(a.ok()) << a.status();
  auto again = sim.Task(Spec(3));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(a->get(), again->get());
  EXPECT_EQ(compiles_.load(), 1);
  // A spec differing in any field is another task.
  TaskSpec other = Spec(3);
  other.options_json = "{}";
  auto b = sim.Task(other);
  ASSERT_TRUE(b.ok());
  EXPECT_NE(a->get(), b->get());
  EXPECT_EQ(compiles_.load(), 2);
}

TEST_F(SimulatorTest, EvictsLeastRecentlyUsed) {
  Simulator sim(registry_, 2);
  ASSERT_TRUE(sim.Task(Spec(3)).ok());
  ASSERT_TRUE(sim.Task(Spec(4)).ok());
  ASSERT_TRUE(sim.Task(Spec(3)).ok());  // 3 is now the most recent
  ASSERT_TRUE(sim.Task(Spec(5)).ok());  // evicts 4
  EXPECT_EQ(compiles_.load(), 3);
  ASSERT_TRUE(sim.Task(Spec(3)).ok());
  EXPECT_EQ(compiles_.load(), 3);
  ASSERT_TRUE(sim.Task(Spec(4)).ok());
  EXPECT_EQ(compiles_.load(), 4);
}

TEST_F(SimulatorTest, EvictedTaskStaysAliveForItsGenerator) {
  Simulator sim(registry_, 1);
  auto gen = sim.Successors(Spec(3), Deadline::Infinite(), nullptr);
  ASSERT_TRUE(gen.ok()) << gen.status();
  ASSERT_TRUE(sim.Task(Spec(7)).ok());  // evicts the task the generator uses
  auto reset = sim.Reset(Spec(3), false, Deadline::Infinite());
  ASSERT_TRUE(reset.ok());
  ExpandResult out;
  StateView start = reset->info.initial.view();
  ASSERT_TRUE((*gen)->Expand(absl::MakeConstSpan(&start, 1), out).ok());
  EXPECT_EQ(out.num_successors(), 1u);
}

TEST_F(SimulatorTest, ConcurrentCallersShareOneTask) {
  Simulator sim(registry_, 8);
  std::vector<std::vector<const WorldTask*>> seen(8);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 60; ++i) {
        auto task = sim.Task(Spec(3 + (i + t) % 6));
        seen[t].push_back(task.ok() && (i + t) % 6 == 0 ? task->get() : nullptr);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  auto three = sim.Task(Spec(3));
  ASSERT_TRUE(three.ok());
  // Racing compiles of one spec may happen, but every caller gets the one cached task.
  for (int t = 0; t < 8; ++t) {
    for (int i = 0; i < 60; ++i) {
      if ((i + t) % 6 == 0) {
        EXPECT_EQ(seen[t][i], three->get()) << t << " " << i;
      }
    }
  }
}

TEST_F(SimulatorTest, ResetRendersAndSteps) {
  Simulator sim(registry_);
  auto reset = sim.Reset(Spec(3), true, Deadline::Infinite());
  ASSERT_TRUE(reset.ok()) << reset.status();
  ASSERT_TRUE(reset->observation.has_value());
  ASSERT_TRUE(reset->observation->truth.has_value());
  EXPECT_EQ(reset->observation->truth->atoms, (std::vector<Atom>{Atom{"at", {"c0"}}}));
  const GroundAction first{"move", {"c0", "c1"}};
  EXPECT_EQ(reset->info.FindAction(first), std::optional<ActionId>(0));

  auto step = sim.Step(Spec(3), reset->info.initial, 0, Deadline::Infinite());
  ASSERT_TRUE(step.ok());
  ASSERT_TRUE(step->has_value());
  EXPECT_TRUE((*step)->Has(1));
  // (move c1 c0) does not apply in the start state.
  auto blocked = sim.Step(Spec(3), reset->info.initial, 1, Deadline::Infinite());
  ASSERT_TRUE(blocked.ok());
  EXPECT_FALSE(blocked->has_value());
}

TEST_F(SimulatorTest, ErrorCodes) {
  Simulator sim(registry_);
  TaskSpec unknown = Spec(3);
  unknown.world = "nope";
  EXPECT_EQ(sim.Reset(unknown, false, Deadline::Infinite()).status().code(),
            absl::StatusCode::kNotFound);
  TaskSpec bad = Spec(3);
  bad.problem_pddl = "bad";
  EXPECT_EQ(sim.Reset(bad, false, Deadline::Infinite()).status().code(),
            absl::StatusCode::kInvalidArgument);
  auto reset = sim.Reset(Spec(3), false, Deadline::Infinite());
  ASSERT_TRUE(reset.ok());
  EXPECT_EQ(sim.Step(Spec(3), reset->info.initial, 99, Deadline::Infinite()).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(sim.Step(Spec(3), State(200), 0, Deadline::Infinite()).status().code(),
            absl::StatusCode::kInvalidArgument);
  Deadline past = Deadline::In(absl::ZeroDuration());
  EXPECT_EQ(sim.Reset(Spec(3), false, past).status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_EQ(sim.Step(Spec(3), reset->info.initial, 0, past).status().code(),
            absl::StatusCode::kDeadlineExceeded);
}

TEST_F(SimulatorTest, SuccessorsHonourCancelAndDeadline) {
  Simulator sim(registry_);
  auto reset = sim.Reset(Spec(4), false, Deadline::Infinite());
  ASSERT_TRUE(reset.ok());
  StateView start = reset->info.initial.view();
  ExpandResult out;

  CancellationFlag cancel;
  auto gen = sim.Successors(Spec(4), Deadline::Infinite(), &cancel);
  ASSERT_TRUE(gen.ok());
  ASSERT_TRUE((*gen)->Expand(absl::MakeConstSpan(&start, 1), out).ok());
  cancel.Cancel();  // checked on every call, not only at creation
  EXPECT_EQ((*gen)->Expand(absl::MakeConstSpan(&start, 1), out).code(),
            absl::StatusCode::kCancelled);

  auto late = sim.Successors(Spec(4), Deadline::In(absl::Milliseconds(30)), nullptr);
  ASSERT_TRUE(late.ok());
  ASSERT_TRUE((*late)->Expand(absl::MakeConstSpan(&start, 1), out).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ((*late)->Expand(absl::MakeConstSpan(&start, 1), out).code(),
            absl::StatusCode::kDeadlineExceeded);

  State wrong(500);
  StateView wrong_view = wrong.view();
  auto fresh = sim.Successors(Spec(4), Deadline::Infinite(), nullptr);
  ASSERT_TRUE(fresh.ok());
  EXPECT_EQ((*fresh)->Expand(absl::MakeConstSpan(&wrong_view, 1), out).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(SimulatorTest, ZeroCapacityCompilesEveryTime) {
  Simulator sim(registry_, 0);
  ASSERT_TRUE(sim.Task(Spec(3)).ok());
  ASSERT_TRUE(sim.Task(Spec(3)).ok());
  EXPECT_EQ(compiles_.load(), 2);
}

}  // namespace
}  // namespace symbolizer::sim

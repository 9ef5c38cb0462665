// Small explicit search spaces for the engine tests: a grid maze with one-hot coordinates and
// a row of switches, each exposed through a SuccessorGenerator that counts its calls, can be
// told to fail, and replays plans (so every returned plan is validated independently of the
// engine that found it).
#ifndef SYMBOLIZER_TESTS_SEARCH_FIXTURES_H_
#define SYMBOLIZER_TESTS_SEARCH_FIXTURES_H_

#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/successor/successor_generator.h"
#include "core/task/task.h"

namespace symbolizer::testing_search {

// A world as a pure function: the legal (action, successor) pairs of a state, ascending action.
using SuccessorFn = std::function<void(const State&, std::vector<std::pair<ActionId, State>>&)>;

class FnSuccessors : public SuccessorGenerator {
 public:
  FnSuccessors(SuccessorFn fn, size_t batch = 1) : fn_(std::move(fn)), batch_(batch) {}

  absl::Status Expand(absl::Span<const StateView> states, ExpandResult& out) override {
    ++calls_;
    states_expanded_ += static_cast<int64_t>(states.size());
    max_batch_seen_ = std::max(max_batch_seen_, states.size());
    if (on_call_) on_call_(calls_);
    if (fail_after_ >= 0 && calls_ > fail_after_) {
      return absl::UnavailableError("fixture: simulated transport failure");
    }
    out.Clear(states.empty() ? 0 : states[0].bits.size());
    std::vector<std::pair<ActionId, State>> succ;
    for (const StateView& s : states) {
      succ.clear();
      fn_(State(s), succ);
      for (const auto& [a, t] : succ) out.Add(a, t.bits);
      out.EndParent();
    }
    if (corrupt_) out.begin.pop_back();
    return absl::OkStatus();
  }
  size_t preferred_batch() const override { return batch_; }

  // The successor of `s` under `a`, or nullopt when `a` is not legal there.
  std::optional<State> Step(const State& s, ActionId a) const {
    std::vector<std::pair<ActionId, State>> succ;
    fn_(s, succ);
    for (auto& [b, t] : succ) {
      if (b == a) return t;
    }
    return std::nullopt;
  }
  // True when `plan` is executable from the task's initial state and ends in a goal state.
  bool Validates(const TaskInfo& task, const std::vector<ActionId>& plan) const {
    State s = task.initial;
    for (ActionId a : plan) {
      std::optional<State> next = Step(s, a);
      if (!next) return false;
      s = *next;
    }
    return task.IsGoal(s.view());
  }

  int64_t calls() const { return calls_; }
  int64_t states_expanded() const { return states_expanded_; }
  size_t max_batch_seen() const { return max_batch_seen_; }
  void FailAfter(int64_t calls) { fail_after_ = calls; }
  void Corrupt() { corrupt_ = true; }
  void OnCall(std::function<void(int64_t)> f) { on_call_ = std::move(f); }

 private:
  SuccessorFn fn_;
  size_t batch_;
  int64_t calls_ = 0;
  int64_t states_expanded_ = 0;
  size_t max_batch_seen_ = 0;
  int64_t fail_after_ = -1;
  bool corrupt_ = false;
  std::function<void(int64_t)> on_call_;
};

// A W x H grid; '#' cells are walls. Atoms: x0..x{W-1}, y0..y{H-1} (one-hot); actions up, down,
// left, right. The goal is the two coordinate atoms of the goal cell.
struct Grid {
  std::vector<std::string> rows;  // rows[y][x]
  int sx = 0, sy = 0, gx = 0, gy = 0;

  int W() const { return static_cast<int>(rows[0].size()); }
  int H() const { return static_cast<int>(rows.size()); }
  bool Free(int x, int y) const {
    return x >= 0 && y >= 0 && x < W() && y < H() && rows[y][x] != '#';
  }

  TaskInfo Task() const {
    TaskInfo t;
    t.problem_name = "grid";
    for (int x = 0; x < W(); ++x) t.atoms.push_back(Atom{"x", {absl::StrCat(x)}});
    for (int y = 0; y < H(); ++y) t.atoms.push_back(Atom{"y", {absl::StrCat(y)}});
    for (const char* name : {"up", "down", "left", "right"})
      t.actions.push_back(GroundAction{name, {}});
    t.initial = Encode(sx, sy);
    t.goal = {GoalLiteral{static_cast<AtomId>(gx)}, GoalLiteral{static_cast<AtomId>(W() + gy)}};
    t.BuildIndex();
    return t;
  }
  State Encode(int x, int y) const {
    State s(static_cast<size_t>(W() + H()));
    s.Set(static_cast<AtomId>(x));
    s.Set(static_cast<AtomId>(W() + y));
    return s;
  }
  SuccessorFn Fn() const {
    Grid g = *this;
    return [g](const State& s, std::vector<std::pair<ActionId, State>>& out) {
      int x = 0, y = 0;
      for (int i = 0; i < g.W(); ++i)
        if (s.Has(static_cast<AtomId>(i))) x = i;
      for (int j = 0; j < g.H(); ++j)
        if (s.Has(static_cast<AtomId>(g.W() + j))) y = j;
      const int dx[] = {0, 0, -1, 1}, dy[] = {-1, 1, 0, 0};
      for (ActionId a = 0; a < 4; ++a) {
        if (g.Free(x + dx[a], y + dy[a])) out.emplace_back(a, g.Encode(x + dx[a], y + dy[a]));
      }
    };
  }
  // Shortest path length by a plain BFS over cells; -1 when unreachable.
  int Distance() const {
    std::vector<int> d(static_cast<size_t>(W() * H()), -1);
    std::deque<std::pair<int, int>> q{{sx, sy}};
    d[static_cast<size_t>(sy * W() + sx)] = 0;
    while (!q.empty()) {
      auto [x, y] = q.front();
      q.pop_front();
      const int dx[] = {0, 0, -1, 1}, dy[] = {-1, 1, 0, 0};
      for (int k = 0; k < 4; ++k) {
        const int nx = x + dx[k], ny = y + dy[k];
        if (!Free(nx, ny) || d[static_cast<size_t>(ny * W() + nx)] >= 0) continue;
        d[static_cast<size_t>(ny * W() + nx)] = d[static_cast<size_t>(y * W() + x)] + 1;
        q.emplace_back(nx, ny);
      }
    }
    return d[static_cast<size_t>(gy * W() + gx)];
  }
};

// N switches, all off; action i turns switch i on, action N+i turns it off. Goal: the listed
// switches on, the listed others off (a negative literal). 2^N states.
struct Switches {
  int n = 8;
  std::vector<int> want_on;
  std::vector<int> want_off;
  std::vector<int> initially_on;

  TaskInfo Task() const {
    TaskInfo t;
    t.problem_name = "switches";
    for (int i = 0; i < n; ++i) t.atoms.push_back(Atom{"on", {absl::StrCat("s", i)}});
    for (int i = 0; i < n; ++i)
      t.actions.push_back(GroundAction{"turn-on", {absl::StrCat("s", i)}});
    for (int i = 0; i < n; ++i)
      t.actions.push_back(GroundAction{"turn-off", {absl::StrCat("s", i)}});
    t.initial = State(static_cast<size_t>(n));
    for (int i : initially_on) t.initial.Set(static_cast<AtomId>(i));
    for (int i : want_on) t.goal.push_back(GoalLiteral{static_cast<AtomId>(i), true});
    for (int i : want_off) t.goal.push_back(GoalLiteral{static_cast<AtomId>(i), false});
    t.BuildIndex();
    return t;
  }
  SuccessorFn Fn() const {
    const int n_ = n;
    return [n_](const State& s, std::vector<std::pair<ActionId, State>>& out) {
      for (int i = 0; i < n_; ++i) {
        if (!s.Has(static_cast<AtomId>(i))) {
          State t = s;
          t.Set(static_cast<AtomId>(i));
          out.emplace_back(static_cast<ActionId>(i), t);
        }
      }
      for (int i = 0; i < n_; ++i) {
        if (s.Has(static_cast<AtomId>(i))) {
          State t = s;
          t.Set(static_cast<AtomId>(i), false);
          out.emplace_back(static_cast<ActionId>(n_ + i), t);
        }
      }
    };
  }
};

inline Grid Maze() {
  Grid g;
  g.rows = {
      "..........", ".########.", ".#......#.", ".#.####.#.", ".#.#..#.#.",
      ".#.#.##.#.", ".#.#....#.", ".#.######.", ".#........", ".#########",
  };
  g.sx = 0;
  g.sy = 9;
  g.gx = 4;
  g.gy = 4;
  return g;
}

}  // namespace symbolizer::testing_search

#endif  // SYMBOLIZER_TESTS_SEARCH_FIXTURES_H_

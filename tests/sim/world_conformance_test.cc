// The world conformance suite: every world registered by RegisterBuiltinWorlds, on each of its
// example tasks, must be deterministic (same input, same bytes, also for Render), pure (Step and
// Expand leave their input alone; Expand agrees with Step for every action), safe to call from
// 4 threads at once with identical results, render in a valid format at the requested size, and
// agree with its PDDL model: along a seeded random walk the world's ground truth after each
// legal action equals the PDDL successor of the PDDL state with the same atoms. The atoms a world
// calls static keep their initial value in every successor along the walk (a search stores them
// once).
#include <algorithm>
#include <cstring>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "core/image/image_codec.h"
#include "core/util/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/world/world.h"

namespace symbolizer::sim {
namespace {

constexpr int kWalkLength = 16;
constexpr int kThreads = 4;

struct Case {
  std::string world;
  size_t index = 0;
  TaskSpec spec;
};

std::vector<Case> AllCases() {
  WorldRegistry registry;
  RegisterBuiltinWorlds(registry);
  std::vector<Case> cases;
  for (const WorldEntry* entry : registry.List()) {
    if (!entry->examples) continue;
    std::vector<TaskSpec> examples = entry->examples();
    for (size_t i = 0; i < examples.size(); ++i) {
      cases.push_back(Case{entry->name, i, std::move(examples[i])});
    }
  }
  return cases;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.world << " example " << c.index; }

bool SameResult(const ExpandResult& a, const ExpandResult& b) {
  return a.words_per_state == b.words_per_state && a.begin == b.begin && a.action == b.action &&
         a.bits == b.bits && a.snapshots == b.snapshots;
}

State SuccessorState(const ExpandResult& r, size_t j) { return State(r.successor(j)); }

class WorldConformanceTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    RegisterBuiltinWorlds(registry_);
    auto world = registry_.Find(GetParam().world);
    ASSERT_TRUE(world.ok()) << world.status();
    world_ = *world;
    auto task = world_->Compile(GetParam().spec);
    ASSERT_TRUE(task.ok()) << GetParam().world << " example " << GetParam().index << ": "
                           << task.status();
    task_ = *task;
    walk_ = RandomWalk(GetParam().index + 1);
  }

  // States of a seeded random walk from the initial state (the initial state first).
  std::vector<State> RandomWalk(uint64_t seed) const {
    SplitMix64 rng(seed);
    std::vector<State> states{task_->info().initial};
    ExpandResult out;
    for (int i = 0; i < kWalkLength; ++i) {
      const StateView v = states.back().view();
      if (!task_->Expand(absl::MakeConstSpan(&v, 1), out).ok() || out.num_successors() == 0) break;
      states.push_back(SuccessorState(out, rng.Below(out.num_successors())));
    }
    return states;
  }

  ExpandResult ExpandOne(const State& s) const {
    ExpandResult out;
    const StateView v = s.view();
    const absl::Status status = task_->Expand(absl::MakeConstSpan(&v, 1), out);
    EXPECT_TRUE(status.ok()) << status;
    return out;
  }

  WorldRegistry registry_;
  const World* world_ = nullptr;
  std::shared_ptr<const WorldTask> task_;
  std::vector<State> walk_;
};

TEST_P(WorldConformanceTest, CompileIsDeterministic) {
  auto again = world_->Compile(GetParam().spec);
  ASSERT_TRUE(again.ok());
  const TaskInfo& a = task_->info();
  const TaskInfo& b = (*again)->info();
  EXPECT_EQ(a.objects, b.objects);
  EXPECT_EQ(a.atoms, b.atoms);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.initial, b.initial);
  EXPECT_EQ(a.static_atoms, b.static_atoms);
  EXPECT_EQ(a.initial.bits.size(), a.words_per_state());
  EXPECT_FALSE(a.actions.empty());
}

TEST_P(WorldConformanceTest, CompileHonoursItsBudget) {
  // Before: the Bullet and kitchen worlds ignored the call's budget (its deadline and limits).
  CompileBudget over;
  over.stop.deadline = Deadline::In(absl::ZeroDuration());
  EXPECT_EQ(world_->Compile(GetParam().spec, over).status().code(),
            absl::StatusCode::kDeadlineExceeded);
  CompileBudget small;
  small.limits.max_objects = task_->info().objects.size() - 1;
  const absl::Status refused = world_->Compile(GetParam().spec, small).status();
  EXPECT_EQ(refused.code(), absl::StatusCode::kResourceExhausted) << refused;
}

TEST_P(WorldConformanceTest, ExpandAgreesWithStepAndIsPure) {
  const TaskInfo& info = task_->info();
  for (const State& s : walk_) {
    const State copy = s;
    const ExpandResult r = ExpandOne(s);
    ASSERT_EQ(r.num_parents(), 1u);
    EXPECT_EQ(r.words_per_state, info.words_per_state());
    EXPECT_TRUE(std::is_sorted(r.action.begin(), r.action.end()));
    EXPECT_TRUE(SameResult(r, ExpandOne(s)));  // deterministic
    size_t j = 0;
    for (ActionId a = 0; a < info.actions.size(); ++a) {
      auto next = task_->Step(s.view(), a);
      ASSERT_TRUE(next.ok()) << next.status();
      const bool listed = j < r.num_successors() && r.action[j] == a;
      ASSERT_EQ(next->has_value(), listed) << info.actions[a].ToString();
      if (listed) {
        EXPECT_EQ(**next, SuccessorState(r, j)) << info.actions[a].ToString();
        ++j;
      }
    }
    EXPECT_EQ(j, r.num_successors());
    EXPECT_EQ(s, copy);  // neither call touched its input
  }
  // A batch gives the concatenation of single expansions.
  std::vector<StateView> views;
  for (const State& s : walk_) views.push_back(s.view());
  ExpandResult batch;
  ASSERT_TRUE(task_->Expand(views, batch).ok());
  ASSERT_EQ(batch.num_parents(), walk_.size());
  for (size_t i = 0; i < walk_.size(); ++i) {
    const ExpandResult one = ExpandOne(walk_[i]);
    ASSERT_EQ(batch.begin[i + 1] - batch.begin[i], one.num_successors());
    for (size_t k = 0; k < one.num_successors(); ++k) {
      EXPECT_EQ(batch.action[batch.begin[i] + k], one.action[k]);
      EXPECT_EQ(SuccessorState(batch, batch.begin[i] + k), SuccessorState(one, k));
    }
  }
}

TEST_P(WorldConformanceTest, StaticAtomsNeverChange) {
  const TaskInfo& info = task_->info();
  EXPECT_TRUE(std::is_sorted(info.static_atoms.begin(), info.static_atoms.end()));
  for (AtomId a : info.static_atoms) ASSERT_LT(a, info.atoms.size());
  for (const State& s : walk_) {
    const ExpandResult r = ExpandOne(s);
    for (size_t j = 0; j < r.num_successors(); ++j) {
      const State next = SuccessorState(r, j);
      for (AtomId a : info.static_atoms) {
        ASSERT_EQ(next.Has(a), info.initial.Has(a))
            << info.atoms[a].ToString() << " after " << info.actions[r.action[j]].ToString();
      }
    }
  }
}

// The mutex groups a world names are disjoint and hold (at most one atom each) in its initial
// state and every successor along the walk.
TEST_P(WorldConformanceTest, MutexGroupsHold) {
  const TaskInfo& info = task_->info();
  std::vector<char> grouped(info.atoms.size(), 0);
  for (const std::vector<AtomId>& g : info.mutex_groups) {
    for (AtomId a : g) {
      ASSERT_LT(a, info.atoms.size());
      ASSERT_FALSE(grouped[a]) << info.atoms[a].ToString() << " is in two groups";
      grouped[a] = 1;
    }
  }
  auto check = [&](const State& s, absl::string_view after) {
    for (const std::vector<AtomId>& g : info.mutex_groups) {
      std::vector<std::string> holding;
      for (AtomId a : g) {
        if (s.Has(a)) holding.push_back(info.atoms[a].ToString());
      }
      ASSERT_LE(holding.size(), 1u) << absl::StrJoin(holding, " ") << " after " << after;
    }
  };
  check(info.initial, "the start");
  for (const State& s : walk_) {
    const ExpandResult r = ExpandOne(s);
    for (size_t j = 0; j < r.num_successors(); ++j) {
      check(SuccessorState(r, j), info.actions[r.action[j]].ToString());
    }
  }
}

TEST_P(WorldConformanceTest, RejectsMalformedInput) {
  const TaskInfo& info = task_->info();
  const State& s = info.initial;
  EXPECT_EQ(task_->Step(s.view(), static_cast<ActionId>(info.actions.size())).status().code(),
            absl::StatusCode::kInvalidArgument);
  State bad = s;
  bad.bits.push_back(0);
  EXPECT_EQ(task_->Step(bad.view(), 0).status().code(), absl::StatusCode::kInvalidArgument);
  ExpandResult out;
  const StateView v = bad.view();
  EXPECT_EQ(task_->Expand(absl::MakeConstSpan(&v, 1), out).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_P(WorldConformanceTest, ConcurrentCallsGiveIdenticalResults) {
  std::vector<ExpandResult> reference;
  for (const State& s : walk_) reference.push_back(ExpandOne(s));
  auto first_render = task_->Render(walk_.back().view(), RenderOptions{});
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 2; ++round) {
        for (size_t i = 0; i < walk_.size(); ++i) {
          const size_t k = (i + t) % walk_.size();  // threads visit states in different orders
          ExpandResult out;
          const StateView v = walk_[k].view();
          if (!task_->Expand(absl::MakeConstSpan(&v, 1), out).ok() ||
              !SameResult(out, reference[k])) {
            ++mismatches[t];
          }
          if (reference[k].num_successors() > 0) {
            auto next = task_->Step(v, reference[k].action[0]);
            if (!next.ok() || !next->has_value() || **next != SuccessorState(reference[k], 0)) {
              ++mismatches[t];
            }
          }
        }
        auto obs = task_->Render(walk_.back().view(), RenderOptions{});
        if (obs.ok() != first_render.ok() ||
            (obs.ok() && (obs->image != first_render->image || obs->text != first_render->text))) {
          ++mismatches[t];
        }
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

TEST_P(WorldConformanceTest, RenderIsDeterministicAndWellFormed) {
  for (size_t i = 0; i < walk_.size(); i += std::max<size_t>(1, walk_.size() / 3)) {
    const State& s = walk_[i];
    auto obs = task_->Render(s.view(), RenderOptions{});
    if (obs.status().code() == absl::StatusCode::kUnimplemented) GTEST_SKIP() << "no view";
    ASSERT_TRUE(obs.ok()) << obs.status();
    auto again = task_->Render(s.view(), RenderOptions{});
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(obs->image, again->image);
    EXPECT_EQ(obs->text, again->text);
    ASSERT_TRUE(obs->truth.has_value());
    std::vector<Atom> truth = obs->truth->atoms, measured = task_->GroundTruth(s.view());
    std::sort(truth.begin(), truth.end());
    std::sort(measured.begin(), measured.end());
    EXPECT_EQ(truth, measured);
    if (!obs->has_image()) {
      EXPECT_FALSE(obs->text.empty());
      EXPECT_TRUE(obs->mime_type.empty());
      continue;
    }
    EXPECT_EQ(obs->mime_type, "image/png");
    EXPECT_EQ(obs->image.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    auto image = image::DecodeImage(obs->image);
    ASSERT_TRUE(image.ok());
    EXPECT_GE(image->cols, 64);
    EXPECT_GE(image->rows, 64);
    // Requested sizes are honoured.
    auto sized = task_->Render(s.view(), RenderOptions{320, 240, "jpeg"});
    ASSERT_TRUE(sized.ok()) << sized.status();
    EXPECT_EQ(sized->mime_type, "image/jpeg");
    EXPECT_EQ(sized->image.substr(0, 3), std::string("\xff\xd8\xff", 3));
    EXPECT_EQ(image::DecodeImage(sized->image)->size(), cv::Size(320, 240));
    auto wide = task_->Render(s.view(), RenderOptions{2 * image->cols, 0, "png"});
    ASSERT_TRUE(wide.ok());
    auto wide_image = image::DecodeImage(wide->image);
    EXPECT_EQ(wide_image->cols, 2 * image->cols);
    EXPECT_EQ(task_->Render(s.view(), RenderOptions{0, 0, "gif"}).status().code(),
              absl::StatusCode::kInvalidArgument);
  }
}

// The PDDL model of the example: world "pddl" on the same domain and problem, with every
// type-consistent atom so any state the world reports can be mapped into it.
TEST_P(WorldConformanceTest, GroundTruthAgreesWithPddlModelOnRandomWalks) {
  if (GetParam().world == "pddl") GTEST_SKIP() << "the PDDL world is its own model";
  auto pddl_world = registry_.Find("pddl");
  if (!pddl_world.ok()) GTEST_SKIP() << "no pddl world in this build";
  if (GetParam().spec.domain_pddl.empty()) GTEST_SKIP() << "example without domain text";
  auto model = (*pddl_world)
                   ->Compile(TaskSpec{"pddl", GetParam().spec.domain_pddl,
                                      GetParam().spec.problem_pddl, "{\"all_atoms\": true}"});
  ASSERT_TRUE(model.ok()) << model.status();
  const TaskInfo& info = task_->info();
  const TaskInfo& model_info = (*model)->info();
  for (const State& s : walk_) {
    auto model_state = model_info.StateFromAtoms(task_->GroundTruth(s.view()));
    ASSERT_TRUE(model_state.ok()) << model_state.status();
    const ExpandResult r = ExpandOne(s);
    std::set<std::string> world_legal;
    for (size_t j = 0; j < r.num_successors(); ++j) {
      const GroundAction& action = info.actions[r.action[j]];
      world_legal.insert(action.ToString());
      auto id = model_info.FindAction(action);
      ASSERT_TRUE(id.has_value()) << action.ToString() << " is not in the PDDL model";
      auto next = (*model)->Step(model_state->view(), *id);
      ASSERT_TRUE(next.ok());
      ASSERT_TRUE(next->has_value()) << action.ToString() << " is illegal in the PDDL model";
      std::vector<Atom> world_atoms = task_->GroundTruth(r.successor(j));
      std::vector<Atom> model_atoms = model_info.AtomsOf((*next)->view());
      std::sort(world_atoms.begin(), world_atoms.end());
      std::sort(model_atoms.begin(), model_atoms.end());
      EXPECT_EQ(world_atoms, model_atoms) << "after " << action.ToString();
    }
    // Symbolic worlds (no snapshots) must allow exactly the PDDL model's actions; physics
    // worlds may reject more (an unstable result is not applicable).
    if (r.snapshots.empty() && s.snapshot.empty()) {
      const ExpandResult m = [&] {
        ExpandResult out;
        const StateView v = model_state->view();
        EXPECT_TRUE((*model)->Expand(absl::MakeConstSpan(&v, 1), out).ok());
        return out;
      }();
      std::set<std::string> model_legal;
      for (ActionId a : m.action) model_legal.insert(model_info.actions[a].ToString());
      EXPECT_EQ(world_legal, model_legal);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllWorlds, WorldConformanceTest, ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = absl::StrCat(info.param.world, "_", info.param.index);
                           for (char& c : name) {
                             if (!absl::ascii_isalnum(c)) c = '_';
                           }
                           return name;
                         });

// Every option of a world's schema, written out with its default value (camera: {}).
std::string DefaultsJson(const OptionSchema& schema) {
  std::vector<std::string> fields;
  for (const OptionSpec& o : schema) {
    const bool text = o.type == OptionSpec::Type::kString || o.type == OptionSpec::Type::kChoice;
    const std::string value = o.type == OptionSpec::Type::kObject ? "{}"
                              : text ? absl::StrCat("\"", o.default_text, "\"")
                                     : o.default_text;
    fields.push_back(absl::StrCat("\"", o.name, "\": ", value));
  }
  return absl::StrCat("{", absl::StrJoin(fields, ", "), "}");
}

TEST(WorldOptionsTest, EveryWorldReadsItsSchemaAndNamesWhatItRefuses) {
  WorldRegistry registry;
  RegisterBuiltinWorlds(registry);
  for (const WorldEntry* entry : registry.List()) {
    SCOPED_TRACE(entry->name);
    const World* world = *registry.Find(entry->name);
    std::vector<std::string> names;
    for (const OptionSpec& o : entry->options) names.push_back(o.name);
    std::vector<std::string> declared;
    for (const OptionSpec& o : world->options()) declared.push_back(o.name);
    EXPECT_EQ(names, declared) << "the entry lists the world's own schema";
    EXPECT_EQ(registry.components().Find(entry->name)->options.size(), names.size());
    std::vector<TaskSpec> examples = entry->examples();
    ASSERT_FALSE(examples.empty());
    TaskSpec spec = examples[0];
    auto plain = world->Compile(spec);
    ASSERT_TRUE(plain.ok()) << plain.status();

    // The defaults, given explicitly, compile to the same task.
    spec.options_json = DefaultsJson(entry->options);
    auto explicit_defaults = world->Compile(spec);
    ASSERT_TRUE(explicit_defaults.ok()) << spec.options_json << ": " << explicit_defaults.status();
    EXPECT_EQ((*explicit_defaults)->info().initial.bits, (*plain)->info().initial.bits);
    EXPECT_EQ((*explicit_defaults)->info().atoms.size(), (*plain)->info().atoms.size());

    spec.options_json = R"({"no_such_option": 1})";
    auto unknown = world->Compile(spec);
    EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(unknown.status().message()),
                ::testing::HasSubstr(
                    absl::StrCat("world ", entry->name, " has no option 'no_such_option'")));
    spec.options_json = "[1]";
    EXPECT_EQ(world->Compile(spec).status().code(), absl::StatusCode::kInvalidArgument);
  }
}

TEST(WorldOptionsTest, BadValuesNameTheWorldTheOptionAndWhatItAccepts) {
  WorldRegistry registry;
  RegisterBuiltinWorlds(registry);
  struct Bad {
    std::string world, options, expected;
  };
  for (const Bad& bad : std::vector<Bad>{
           {"pddl", R"({"all_atoms": 3})", "world pddl: option all_atoms=3 must be true or false"},
           {"sprite-blocks", R"({"all_atoms": "maybe"})",
            "option all_atoms=maybe must be true or false"},
           {"viplan-household", R"({"seed": -1})",
            "world viplan-household: option seed=-1 must be an integer in [0, "
            "9223372036854775807]"},
           {"viplan-household", R"({"seed": 1.5})", "option seed=1.5 must be an integer"},
           {"bullet-blocks", R"({"max_settle_steps": 5})",
            "world bullet-blocks: option max_settle_steps=5 must be an integer in [10, 10000], "
            "default 480"},
           {"bullet-blocks", R"({"place_offset": 0.1})",
            "option place_offset=0.1 must be a number in [-0.05, 0.05]"},
           {"bullet-hanoi", R"({"place_offset": 0})",
            "world bullet-hanoi has no option 'place_offset'"},
           {"bullet-hanoi", R"({"camera": [1, 2]})", "option camera=[1,2] must be a JSON object"},
           {"bullet-hanoi", R"({"camera": {"fov": 200}})",
            "world bullet-hanoi: option camera.fov must be degrees in (1, 170)"},
           {"kitchen", R"({"camera": {"eye": [0, 1]}})",
            "world kitchen: option camera.eye must be [x, y, z]"},
           {"kitchen", R"({"camera": {"zoom": 2}})",
            "world kitchen: option camera has no key 'zoom' (keys: eye, target, up, fov)"},
           {"kitchen", R"({"width": 8})",
            "world kitchen: option width=8 must be an integer in [16, 4096]"},
       }) {
    SCOPED_TRACE(bad.world + " " + bad.options);
    auto world = registry.Find(bad.world);
    if (!world.ok()) continue;  // a build without that world
    TaskSpec spec = registry.List()[0]->examples()[0];
    for (const WorldEntry* e : registry.List()) {
      if (e->name == bad.world) spec = e->examples()[0];
    }
    spec.options_json = bad.options;
    auto task = (*world)->Compile(spec);
    EXPECT_EQ(task.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(task.status().message()), ::testing::HasSubstr(bad.expected));
  }
}

}  // namespace
}  // namespace symbolizer::sim

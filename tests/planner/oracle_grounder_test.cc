// The oracle and noisy grounding backends and the grounder factory: exact ground truth through
// the Grounder interface, error codes, and the determinism and rates of the seeded noise.
#include "core/grounding/oracle_grounder.h"

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "absl/container/flat_hash_set.h"
#include "core/grounding/grounder_factory.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace symbolizer {
namespace {

using ::testing::HasSubstr;

// Blocks with a typed robot: on(block, block), ontable(block), clear(block), holding(robot,
// block), handempty(robot).
Vocabulary BlocksVocabulary() {
  Vocabulary v;
  v.domain_name = "blocks";
  v.types = {TypeDef{"block", {}}, TypeDef{"robot", {}}};
  v.predicates = {
      PredicateDef{"on", {Parameter{"?x", "block"}, Parameter{"?y", "block"}}},
      PredicateDef{"ontable", {Parameter{"?x", "block"}}},
      PredicateDef{"clear", {Parameter{"?x", "block"}}},
      PredicateDef{"holding", {Parameter{"?r", "robot"}, Parameter{"?x", "block"}}},
      PredicateDef{"handempty", {Parameter{"?r", "robot"}}},
  };
  return v;
}

// One tower of `n` blocks b0 (bottom) .. b{n-1}, a robot, and a goal reversing the tower.
Observation Tower(int n, const std::string& text = "a tower") {
  GroundTruth truth;
  for (int i = 0; i < n; ++i) truth.objects.push_back(Object{"b" + std::to_string(i), "block"});
  truth.objects.push_back(Object{"r", "robot"});
  truth.atoms.push_back(Atom{"ontable", {"b0"}});
  for (int i = 1; i < n; ++i) {
    truth.atoms.push_back(Atom{"on", {"b" + std::to_string(i), "b" + std::to_string(i - 1)}});
  }
  truth.atoms.push_back(Atom{"clear", {"b" + std::to_string(n - 1)}});
  truth.atoms.push_back(Atom{"handempty", {"r"}});
  for (int i = 1; i < n; ++i) {
    truth.goal.push_back(Atom{"on", {"b" + std::to_string(i - 1), "b" + std::to_string(i)}});
  }
  Observation o;
  o.text = text;
  o.truth = std::move(truth);
  return o;
}

TEST(OracleGrounderTest, ReturnsTheGroundTruth) {
  OracleGrounder oracle;
  Vocabulary v = BlocksVocabulary();
  Observation o = Tower(4);
  o.truth->goal_text = "reverse the tower";
  auto state = oracle.GroundState(v, o, Deadline::Infinite());
  ASSERT_TRUE(state.ok()) << state.status();
  EXPECT_EQ(state->objects, o.truth->objects);
  EXPECT_EQ(state->atoms, o.truth->atoms);
  auto goal =
      oracle.GroundGoal(v, state->objects, " reverse  the\ttower\n", o, Deadline::Infinite());
  ASSERT_TRUE(goal.ok()) << goal.status();
  EXPECT_EQ(goal->literals, o.truth->goal);
  EXPECT_EQ(goal->usage.vlm_calls, 0);
}

TEST(OracleGrounderTest, RefusesGoalTextItCannotRead) {
  OracleGrounder oracle;
  Vocabulary v = BlocksVocabulary();
  Observation o = Tower(3);  // a rendered scene: its truth has a goal but no instruction
  // No text: the scene's own goal.
  auto own = oracle.GroundGoal(v, o.truth->objects, "", o, Deadline::Infinite());
  ASSERT_TRUE(own.ok()) << own.status();
  EXPECT_EQ(own->literals, o.truth->goal);
  // Text it was not given the meaning of: refused, not silently replaced by the scene's goal.
  auto other = oracle.GroundGoal(v, o.truth->objects, "put b0 on top", o, Deadline::Infinite());
  EXPECT_EQ(other.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(other.status().message()), HasSubstr("vlm backend"));
  o.truth->goal_text = "reverse the tower";
  EXPECT_EQ(oracle.GroundGoal(v, o.truth->objects, "put b0 on top", o, Deadline::Infinite())
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(OracleGrounderTest, LeavesOutAtomsOverObjectsNotGiven) {
  OracleGrounder oracle;
  Vocabulary v = BlocksVocabulary();
  Observation o = Tower(3);
  std::vector<Object> some = {Object{"b0", "block"}, Object{"b1", "block"}};
  auto atoms = oracle.GroundAtoms(v, o, some, Deadline::Infinite());
  ASSERT_TRUE(atoms.ok());
  EXPECT_EQ(atoms->atoms, (std::vector<Atom>{Atom{"ontable", {"b0"}}, Atom{"on", {"b1", "b0"}}}));
  // (on b2 b1) and (clear b2) name b2, the robot atom names r: each left-out atom is reported.
  EXPECT_EQ(atoms->diagnostics.size(), 3u);
}

TEST(OracleGrounderTest, ErrorsWithoutTruthOrGoal) {
  OracleGrounder oracle;
  Vocabulary v = BlocksVocabulary();
  Observation plain;
  plain.image = "\x89PNG";
  plain.mime_type = "image/png";
  auto state = oracle.GroundState(v, plain, Deadline::Infinite());
  EXPECT_EQ(state.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(state.status().message()), HasSubstr("ground truth"));
  EXPECT_EQ(oracle.GroundGoal(v, {}, "stack them", plain, Deadline::Infinite()).status().code(),
            absl::StatusCode::kFailedPrecondition);
  Observation no_goal = Tower(3);
  no_goal.truth->goal.clear();
  EXPECT_EQ(oracle.GroundGoal(v, no_goal.truth->objects, "x", no_goal, Deadline::Infinite())
                .status()
                .code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(oracle.PredictSuccessor(v, {}, {}, GroundAction{"pickup", {"b0"}}, Deadline::Infinite())
                .status()
                .code(),
            absl::StatusCode::kUnimplemented);
  EXPECT_EQ(oracle.GroundState(v, Tower(3), Deadline::In(absl::ZeroDuration())).status().code(),
            absl::StatusCode::kDeadlineExceeded);
  Observation bad_type = Tower(3);
  bad_type.truth->objects[0].type = "pyramid";
  EXPECT_EQ(oracle.GroundObjects(v, bad_type, Deadline::Infinite()).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(NoisyGrounderTest, IsDeterministicForSeedAndContent) {
  Vocabulary v = BlocksVocabulary();
  NoiseConfig noise{0.3, 0.5, 7};
  OracleGrounder a(noise), b(noise);
  Observation o = Tower(12);
  auto first = a.GroundState(v, o, Deadline::Infinite());
  auto second = b.GroundState(v, o, Deadline::Infinite());
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first->atoms, second->atoms);
  EXPECT_NE(first->atoms, o.truth->atoms);  // at these rates, 14 atoms are never left intact

  OracleGrounder other_seed(NoiseConfig{0.3, 0.5, 8});
  auto third = other_seed.GroundState(v, o, Deadline::Infinite());
  ASSERT_TRUE(third.ok());
  EXPECT_NE(first->atoms, third->atoms);

  Observation other_content = Tower(12, "the same tower, described differently");
  auto fourth = a.GroundState(v, other_content, Deadline::Infinite());
  ASSERT_TRUE(fourth.ok());
  EXPECT_NE(first->atoms, fourth->atoms);
  EXPECT_NE(ObservationContentKey(o), ObservationContentKey(other_content));
}

// fresh_looks: each look at one observation is an independent reading (a camera's new frame);
// the first is the content's own draw, and a rerun reads the same sequence.
TEST(NoisyGrounderTest, FreshLooksDrawAfreshPerLookAndRepeatPerRun) {
  Vocabulary v = BlocksVocabulary();
  NoiseConfig noise{0.3, 0.5, 7};
  OracleGrounder same(noise);
  noise.fresh_looks = true;
  OracleGrounder fresh(noise), rerun(noise);
  const Observation o = Tower(12);
  std::vector<std::vector<Atom>> looks, again;
  for (int k = 0; k < 3; ++k) {
    auto look = fresh.GroundState(v, o, Deadline::Infinite());
    auto repeated = rerun.GroundState(v, o, Deadline::Infinite());
    ASSERT_TRUE(look.ok() && repeated.ok());
    looks.push_back(look->atoms);
    again.push_back(repeated->atoms);
  }
  auto content = same.GroundState(v, o, Deadline::Infinite());
  ASSERT_TRUE(content.ok());
  EXPECT_EQ(looks[0], content->atoms);
  EXPECT_NE(looks[0], looks[1]);
  EXPECT_NE(looks[1], looks[2]);
  EXPECT_EQ(looks, again);
  // Without fresh_looks, looking again reads the same.
  auto second = same.GroundState(v, o, Deadline::Infinite());
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->atoms, content->atoms);
}

TEST(NoisyGrounderTest, RatesMatchAndSpuriousAtomsAreWellTypedAndFalse) {
  Vocabulary v = BlocksVocabulary();
  const double drop = 0.2, spurious = 0.3;
  OracleGrounder noisy(NoiseConfig{drop, spurious, 42});
  double true_total = 0, dropped = 0, added = 0;
  for (int k = 0; k < 200; ++k) {
    Observation o = Tower(10, "scene " + std::to_string(k));
    auto got = noisy.GroundState(v, o, Deadline::Infinite());
    ASSERT_TRUE(got.ok()) << got.status();
    absl::flat_hash_set<Atom> truth(o.truth->atoms.begin(), o.truth->atoms.end());
    absl::flat_hash_set<Atom> returned;
    for (const Atom& a : got->atoms) {
      EXPECT_TRUE(v.CheckAtom(a, o.truth->objects).ok()) << a.ToString();
      EXPECT_TRUE(returned.insert(a).second) << "duplicate " << a.ToString();
      if (!truth.contains(a)) ++added;
    }
    for (const Atom& a : truth) dropped += !returned.contains(a);
    true_total += static_cast<double>(truth.size());
  }
  // 2400 true atoms: the observed fractions are within a few standard deviations of the rates.
  EXPECT_NEAR(dropped / true_total, drop, 0.03);
  EXPECT_NEAR(added / true_total, spurious, 0.03);
}

TEST(NoisyGrounderTest, ZeroRatesAreExact) {
  Vocabulary v = BlocksVocabulary();
  OracleGrounder quiet(NoiseConfig{0, 0, 99});
  Observation o = Tower(6);
  auto got = quiet.GroundState(v, o, Deadline::Infinite());
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->atoms, o.truth->atoms);
}

TEST(NoisyGrounderTest, FullSpaceDoesNotLoop) {
  // Only one well-typed atom exists and it is true: no spurious atom can be found.
  Vocabulary v;
  v.predicates = {PredicateDef{"lit", {}}};
  Observation o;
  o.text = "on";
  o.truth = GroundTruth{{}, {Atom{"lit", {}}}, {}, ""};
  OracleGrounder noisy(NoiseConfig{0, 5.0, 1});
  auto got = noisy.GroundState(v, o, Deadline::Infinite());
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->atoms, o.truth->atoms);
}

TEST(GrounderFactoryTest, BuildsBackendsByName) {
  GrounderConfig config;
  config.backend = "oracle";
  auto oracle = MakeGrounder(config);
  ASSERT_TRUE(oracle.ok()) << oracle.status();
  auto state = (*oracle)->GroundState(BlocksVocabulary(), Tower(3), Deadline::Infinite());
  ASSERT_TRUE(state.ok());
  EXPECT_EQ(state->atoms, Tower(3).truth->atoms);

  config.backend = "noisy";
  config.noise = NoiseConfig{0.5, 0, 3};
  auto noisy = MakeGrounder(config);
  ASSERT_TRUE(noisy.ok());
  auto noisy_state = (*noisy)->GroundState(BlocksVocabulary(), Tower(20), Deadline::Infinite());
  ASSERT_TRUE(noisy_state.ok());
  EXPECT_LT(noisy_state->atoms.size(), Tower(20).truth->atoms.size());

  config.noise = NoiseConfig{1.5, 0, 3};
  EXPECT_EQ(MakeGrounder(config).status().code(), absl::StatusCode::kInvalidArgument);
  config.noise = NoiseConfig{0.1, -1, 3};
  EXPECT_EQ(MakeGrounder(config).status().code(), absl::StatusCode::kInvalidArgument);

  config.backend = "telepathy";
  auto unknown = MakeGrounder(config);
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(unknown.status().message()), HasSubstr("telepathy"));

  // "vlm" is a known name: its error is about the missing settings, not the name.
  config.backend = "vlm";
  auto vlm = MakeGrounder(config);
  ASSERT_FALSE(vlm.ok());
  EXPECT_THAT(std::string(vlm.status().message()), ::testing::Not(HasSubstr("unknown")));
  EXPECT_EQ(GrounderBackends().Names(), (std::vector<std::string>{"noisy", "oracle", "vlm"}));
}

}  // namespace
}  // namespace symbolizer

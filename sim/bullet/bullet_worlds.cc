// Registration, example tasks and generated problems of the Bullet worlds.
#include "sim/bullet/bullet_worlds.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/util/status_macros.h"
#include "sim/sym_sim_data.h"

namespace symbolizer::sim::bullet {
namespace {

constexpr const char* kColourNames[] = {"red",    "blue", "green", "yellow", "orange",
                                        "purple", "cyan", "pink",  "brown",  "gray"};

std::string BlockName(int i) {
  if (i < 10) return kColourNames[i];
  return absl::StrCat("b", i + 1);
}

class BulletWorld final : public World {
 public:
  explicit BulletWorld(bool hanoi) : hanoi_(hanoi) {}
  OptionSchema options() const override {
    return hanoi_ ? BulletHanoiOptions() : BulletBlocksOptions();
  }
  // The default of the domains the world chooses from by the problem (see bullet_worlds.h).
  absl::string_view BuiltinDomain() const override {
    return hanoi_ ? HanoiDomain() : BlocksDomain();
  }

 private:
  absl::StatusOr<std::shared_ptr<const WorldTask>> DoCompile(
      const TaskSpec& spec, const Options& options, const CompileBudget& budget) const override {
    SYM_ASSIGN_OR_RETURN(std::shared_ptr<const PhysicsTask> task,
                         hanoi_ ? CompileBulletHanoi(spec, options, budget)
                                : CompileBulletBlocks(spec, options, budget));
    return std::shared_ptr<const WorldTask>(std::move(task));
  }

  bool hanoi_;
};

absl::StatusOr<std::shared_ptr<const PhysicsTask>> CompileAs(const BulletWorld& world,
                                                             const TaskSpec& spec) {
  SYM_ASSIGN_OR_RETURN(std::shared_ptr<const WorldTask> task, world.Compile(spec));
  return std::static_pointer_cast<const PhysicsTask>(std::move(task));
}

OptionSpec MaxSettleSteps() {
  return IntOption("max_settle_steps", SettleParams{}.max_steps, 10, 10000,
                   "simulation steps one action may take to settle before it counts as unstable");
}

}  // namespace

OptionSchema BulletBlocksOptions() {
  OptionSchema schema = ViewOptions::Schema();
  schema.push_back(MaxSettleSteps());
  schema.push_back(DoubleOption("place_offset", 0, -0.05, 0.05,
                                "metres a stacked block lands off its support's centre along +x"));
  schema.push_back(StringOption(
      "knock_block", "",
      "a block knocked in the initial scene: once the scene has settled it is given knock_speed "
      "along knock_heading_deg, Bullet settles everything again, and the initial state is read "
      "off the result (a disturbance of a robot's world)"));
  schema.push_back(DoubleOption("knock_speed", 0.6, 0, 5, "m/s given to knock_block"));
  schema.push_back(DoubleOption("knock_heading_deg", 90, -360, 360,
                                "direction of the knock in the table plane, degrees from +x (90: "
                                "+y, away from the row of towers)"));
  return schema;
}

OptionSchema BulletHanoiOptions() {
  OptionSchema schema = ViewOptions::Schema();
  schema.push_back(MaxSettleSteps());
  return schema;
}

absl::StatusOr<std::shared_ptr<const PhysicsTask>> CompileBulletBlocks(const TaskSpec& spec) {
  return CompileAs(BulletWorld(false), spec);
}

absl::StatusOr<std::shared_ptr<const PhysicsTask>> CompileBulletHanoi(const TaskSpec& spec) {
  return CompileAs(BulletWorld(true), spec);
}

absl::string_view BlocksDomain() { return data::EmbeddedFile("bullet/blocks.pddl"); }
absl::string_view BlocksRobotDomain() { return data::EmbeddedFile("pddlgym/blocks.pddl"); }
absl::string_view HanoiDomain() { return data::EmbeddedFile("pddl/hanoi.pddl"); }

std::string BlocksProblem(int num_blocks, int num_towers) {
  num_blocks = std::max(num_blocks, 1);
  num_towers = std::clamp(num_towers, 1, num_blocks);
  std::vector<std::string> names, init, goal;
  for (int i = 0; i < num_blocks; ++i) names.push_back(BlockName(i));
  // Block i goes to tower i % num_towers, stacked in index order.
  std::vector<int> top(num_towers, -1);
  for (int i = 0; i < num_blocks; ++i) {
    int t = i % num_towers;
    if (top[t] < 0) {
      init.push_back(absl::StrCat("(ontable ", names[i], ")"));
    } else {
      init.push_back(absl::StrCat("(on ", names[i], " ", names[top[t]], ")"));
    }
    top[t] = i;
  }
  for (int t : top) init.push_back(absl::StrCat("(clear ", names[t], ")"));
  init.push_back("(handempty)");
  // Goal: one tower, first block on top, last block at the bottom.
  for (int i = 0; i + 1 < num_blocks; ++i) {
    goal.push_back(absl::StrCat("(on ", names[i], " ", names[i + 1], ")"));
  }
  if (goal.empty()) goal.push_back(absl::StrCat("(holding ", names[0], ")"));
  return absl::StrCat("(define (problem blocks-", num_blocks, "-", num_towers, ")\n",
                      "  (:domain blocks)\n  (:objects ", absl::StrJoin(names, " "), " - block)\n",
                      "  (:init ", absl::StrJoin(init, " "), ")\n", "  (:goal (and ",
                      absl::StrJoin(goal, " "), ")))\n");
}

std::string HanoiProblem(int num_disks, int num_pegs) {
  num_disks = std::max(num_disks, 1);
  num_pegs = std::max(num_pegs, 2);
  std::vector<std::string> objects, init, goal;
  std::vector<std::string> pegs, disks;
  for (int p = 1; p <= num_pegs; ++p) pegs.push_back(absl::StrCat("peg", p));
  for (int d = 1; d <= num_disks; ++d) disks.push_back(absl::StrCat("d", d));  // d1 smallest
  objects = pegs;
  objects.insert(objects.end(), disks.begin(), disks.end());
  for (const std::string& p : pegs) {
    for (const std::string& d : disks) init.push_back(absl::StrCat("(smaller ", p, " ", d, ")"));
  }
  for (int a = 0; a < num_disks; ++a) {
    for (int b = 0; b < a; ++b)
      init.push_back(absl::StrCat("(smaller ", disks[a], " ", disks[b], ")"));
  }
  // All disks on the first peg, largest at the bottom.
  init.push_back(absl::StrCat("(on ", disks.back(), " ", pegs[0], ")"));
  goal.push_back(absl::StrCat("(on ", disks.back(), " ", pegs.back(), ")"));
  for (int d = num_disks - 2; d >= 0; --d) {
    init.push_back(absl::StrCat("(on ", disks[d], " ", disks[d + 1], ")"));
    goal.push_back(absl::StrCat("(on ", disks[d], " ", disks[d + 1], ")"));
  }
  init.push_back(absl::StrCat("(clear ", disks[0], ")"));
  for (int p = 1; p < num_pegs; ++p) init.push_back(absl::StrCat("(clear ", pegs[p], ")"));
  return absl::StrCat("(define (problem hanoi-", num_disks, ")\n  (:domain hanoi)\n",
                      "  (:objects ", absl::StrJoin(objects, " "), ")\n", "  (:init ",
                      absl::StrJoin(init, " "), ")\n", "  (:goal (and ", absl::StrJoin(goal, " "),
                      ")))\n");
}

std::vector<TaskSpec> BulletBlocksExamples() {
  std::vector<TaskSpec> out;
  for (auto [n, towers] : {std::pair{3, 2}, std::pair{4, 2}, std::pair{5, 3}}) {
    out.push_back(
        TaskSpec{"bullet-blocks", std::string(BlocksDomain()), BlocksProblem(n, towers), "{}"});
  }
  return out;
}

std::vector<TaskSpec> BulletHanoiExamples() {
  std::vector<TaskSpec> out;
  for (int n : {3, 4})
    out.push_back(TaskSpec{"bullet-hanoi", std::string(HanoiDomain()), HanoiProblem(n), "{}"});
  return out;
}

}  // namespace symbolizer::sim::bullet

namespace symbolizer::sim {

void RegisterBulletWorlds(WorldRegistry& registry) {
  registry.Register(WorldEntry{
      "bullet-blocks",
      "3D blocksworld with Bullet rigid-body physics (settled placements, unstable stacks "
      "rejected), software-rendered",
      [] { return std::make_unique<bullet::BulletWorld>(false); }, bullet::BulletBlocksExamples});
  registry.Register(WorldEntry{
      "bullet-hanoi",
      "3D towers of Hanoi with Bullet physics (tilt-locked disks on pegs), software-rendered",
      [] { return std::make_unique<bullet::BulletWorld>(true); }, bullet::BulletHanoiExamples});
}

}  // namespace symbolizer::sim

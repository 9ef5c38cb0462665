// The one acceptance rule for initial states of the Blocksworld and Hanoi domains: a state is
// accepted by a world that draws or builds a scene (sprite-*, bullet-*) only when it describes a
// scene that can exist, and every such world refuses the others with the same message. The generic
// `pddl` world has no scene and accepts any state PDDL can express (docs/worlds.md, "Which initial
// states the worlds accept").
//
// Blocksworld (predicates on, ontable, clear, holding, and the hand atoms handempty / handfull,
// 0-ary or with a robot argument): every block is on exactly one of the table, one block, or the
// gripper; no block is on itself or on a held block; at most one block is on a block and at most
// one is held; the on atoms form no cycle; (clear x) holds exactly when nothing is on x and x is
// not held; the hand atoms say whether something is held. Hanoi (on, clear, smaller): the smaller
// atoms order the disks totally; every disk is on exactly one peg or larger disk, never on itself;
// at most one disk is on an object; every disk stands on a peg (no cycle); (clear x) holds exactly
// when nothing is on x. An atom the domain lacks is not checked.
#ifndef SYMBOLIZER_SIM_PDDL_SCENE_RULES_H_
#define SYMBOLIZER_SIM_PDDL_SCENE_RULES_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/pddl/pddl.h"
#include "core/task/task.h"

namespace symbolizer::sim {

// The Blocksworld atoms of one task, looked up once. Atom ids are -1 when outside the atom space.
class BlocksRules {
 public:
  // The blocks are the objects of type block when the domain declares that type, else every object
  // not of type robot. INVALID_ARGUMENT when there is none. `info` must be indexed.
  static absl::StatusOr<BlocksRules> For(const pddl::Domain& domain, const TaskInfo& info);

  struct Scene {
    std::vector<int> below;  // per block: the block it is on, -1 when on the table or held
    std::vector<int> above;  // per block: the block on it, -1 when none
    int held = -1;           // the held block, -1 when the hand is empty
  };
  // The scene `bits` describe; INVALID_ARGUMENT naming the atoms when it cannot exist.
  absl::StatusOr<Scene> Read(absl::Span<const uint64_t> bits) const;

  const std::vector<std::string>& blocks() const { return blocks_; }
  int on(int x, int y) const { return on_[x * blocks_.size() + y]; }
  int ontable(int x) const { return ontable_[x]; }
  int clear(int x) const { return clear_[x]; }
  int holding(int x) const { return holding_[x]; }
  const std::vector<int>& handempty() const { return handempty_; }
  const std::vector<int>& handfull() const { return handfull_; }
  bool has_ontable() const { return has_ontable_; }
  bool has_clear() const { return has_clear_; }
  bool has_handempty() const { return has_handempty_; }
  bool has_handfull() const { return has_handfull_; }
  // Every atom id above (the atoms a scene owns), -1 entries included.
  std::vector<int> SceneAtoms() const;

 private:
  std::vector<std::string> blocks_;
  std::vector<int> on_, ontable_, clear_, holding_, handempty_, handfull_;
  bool has_ontable_ = true, has_clear_ = true, has_handempty_ = true, has_handfull_ = true;
};

// The Hanoi atoms of one task. Disks are the objects named as the smaller (second) argument of a
// (smaller ?x ?y) atom of the problem's init; pegs are the other objects.
class HanoiRules {
 public:
  // INVALID_ARGUMENT when there are no pegs or no disks, or the smaller atoms do not order the
  // disks totally. `info` must be indexed.
  static absl::StatusOr<HanoiRules> For(const pddl::Domain& domain, const pddl::Problem& problem,
                                        const TaskInfo& info);

  struct Scene {
    std::vector<int> support;  // per disk: the object it is on
    std::vector<int> above;    // per object: the disk on it, -1 when none
  };
  // The scene `bits` describe; INVALID_ARGUMENT naming the atoms when it cannot exist.
  absl::StatusOr<Scene> Read(absl::Span<const uint64_t> bits) const;

  const std::vector<std::string>& objects() const { return objects_; }
  const std::vector<int>& disk_objects() const { return disk_object_; }  // per disk
  const std::vector<int>& peg_objects() const { return peg_object_; }    // per peg
  int disk_of(int object) const { return disk_of_object_[object]; }      // -1 for a peg
  int rank(int disk) const { return rank_[disk]; }                       // 0 for the smallest
  int on(int disk, int object) const { return on_[disk * objects_.size() + object]; }
  int clear(int object) const { return clear_[object]; }
  bool has_clear() const { return has_clear_; }
  std::vector<int> SceneAtoms() const;

 private:
  std::vector<std::string> objects_;
  std::vector<int> disk_object_, peg_object_, disk_of_object_, rank_, on_, clear_;
  bool has_clear_ = true;
};

}  // namespace symbolizer::sim

#endif  // SYMBOLIZER_SIM_PDDL_SCENE_RULES_H_

#include "sim/pddl/scene_rules.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace symbolizer::sim {
namespace {

int AtomIdOf(const TaskInfo& info, absl::string_view predicate, std::vector<std::string> args) {
  std::optional<AtomId> id = info.FindAtom(Atom{std::string(predicate), std::move(args), false});
  return id ? static_cast<int>(*id) : -1;
}

bool Holds(absl::Span<const uint64_t> bits, int atom) {
  return atom >= 0 && TestBit(bits, static_cast<AtomId>(atom));
}

// (clear x) must hold exactly when `clear` says so.
absl::Status CheckClear(absl::Span<const uint64_t> bits, int atom, const std::string& x, bool clear,
                        absl::string_view covered_by) {
  if (Holds(bits, atom) == clear) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat("(clear ", x, ") is ",
                                                 clear ? "missing" : "stated", " but ", x,
                                                 clear ? " has nothing on it" : covered_by));
}

}  // namespace

absl::StatusOr<BlocksRules> BlocksRules::For(const pddl::Domain& domain, const TaskInfo& info) {
  BlocksRules r;
  const bool typed = std::any_of(domain.types.begin(), domain.types.end(),
                                 [](const TypeDef& t) { return t.name == "block"; });
  for (const Object& o : info.objects) {
    if (typed ? domain.IsSubtype(o.type, "block") : o.type != "robot") r.blocks_.push_back(o.name);
  }
  if (r.blocks_.empty()) return absl::InvalidArgumentError("the problem has no blocks");
  const int n = r.blocks_.size();
  r.on_.assign(n * n, -1);
  for (int i = 0; i < n; ++i) {
    r.ontable_.push_back(AtomIdOf(info, "ontable", {r.blocks_[i]}));
    r.clear_.push_back(AtomIdOf(info, "clear", {r.blocks_[i]}));
    r.holding_.push_back(AtomIdOf(info, "holding", {r.blocks_[i]}));
    for (int j = 0; j < n; ++j)
      r.on_[i * n + j] = AtomIdOf(info, "on", {r.blocks_[i], r.blocks_[j]});
  }
  r.has_ontable_ = domain.FindPredicate("ontable") != nullptr;
  r.has_clear_ = domain.FindPredicate("clear") != nullptr;
  r.has_handempty_ = domain.FindPredicate("handempty") != nullptr;
  r.has_handfull_ = domain.FindPredicate("handfull") != nullptr;
  for (size_t a = 0; a < info.atoms.size(); ++a) {
    if (info.atoms[a].predicate == "handempty") r.handempty_.push_back(a);
    if (info.atoms[a].predicate == "handfull") r.handfull_.push_back(a);
  }
  return r;
}

std::vector<int> BlocksRules::SceneAtoms() const {
  std::vector<int> atoms;
  for (const auto* v : {&on_, &ontable_, &clear_, &holding_, &handempty_, &handfull_}) {
    atoms.insert(atoms.end(), v->begin(), v->end());
  }
  return atoms;
}

absl::StatusOr<BlocksRules::Scene> BlocksRules::Read(absl::Span<const uint64_t> bits) const {
  const int n = blocks_.size();
  Scene scene;
  scene.below.assign(n, -1);
  scene.above.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    std::vector<std::string> supports;
    if (Holds(bits, ontable_[i])) supports.push_back("the table");
    if (Holds(bits, holding_[i])) supports.push_back("the gripper");
    for (int j = 0; j < n; ++j) {
      if (!Holds(bits, on(i, j))) continue;
      supports.push_back(blocks_[j]);
      scene.below[i] = j;
    }
    if (supports.size() > 1) {
      return absl::InvalidArgumentError(absl::StrCat("block ", blocks_[i], " cannot be on ",
                                                     absl::StrJoin(supports, " and "), " at once"));
    }
    if (supports.empty() && has_ontable_) {
      return absl::InvalidArgumentError(
          absl::StrCat("block ", blocks_[i], " is neither on the table, on a block, nor held"));
    }
    if (Holds(bits, holding_[i])) {
      if (scene.held >= 0) {
        return absl::InvalidArgumentError(absl::StrCat("the gripper cannot hold both ",
                                                       blocks_[scene.held], " and ", blocks_[i]));
      }
      scene.held = i;
    }
    if (scene.below[i] == i) {
      return absl::InvalidArgumentError(absl::StrCat("block ", blocks_[i], " cannot be on itself"));
    }
  }
  for (int i = 0; i < n; ++i) {
    const int b = scene.below[i];
    if (b < 0) continue;
    if (b == scene.held) {
      return absl::InvalidArgumentError(
          absl::StrCat("block ", blocks_[i], " cannot be on ", blocks_[b], ", which is held"));
    }
    if (scene.above[b] >= 0) {
      return absl::InvalidArgumentError(absl::StrCat("blocks ", blocks_[scene.above[b]], " and ",
                                                     blocks_[i], " cannot both be on ",
                                                     blocks_[b]));
    }
    scene.above[b] = i;
  }
  for (int i = 0; i < n; ++i) {  // every chain must end on the table (no cycles)
    int b = i, steps = 0;
    while (scene.below[b] >= 0 && steps <= n) b = scene.below[b], ++steps;
    if (steps > n) {
      return absl::InvalidArgumentError(
          absl::StrCat("the on atoms form a cycle through block ", blocks_[i]));
    }
  }
  if (has_clear_) {
    for (int i = 0; i < n; ++i) {
      const bool held = i == scene.held;
      absl::Status s = CheckClear(bits, clear_[i], blocks_[i], scene.above[i] < 0 && !held,
                                  held ? " is held" : " has a block on it");
      if (!s.ok()) return s;
    }
  }
  const bool empty = scene.held < 0;
  if ((empty ? handempty_ : handfull_).empty() && (empty ? has_handempty_ : has_handfull_)) {
    return absl::InvalidArgumentError(empty ? "(handempty) is missing although nothing is held"
                                            : "(handfull) is missing although a block is held");
  }
  for (int a : handempty_) {
    if (Holds(bits, a) != empty) {
      return absl::InvalidArgumentError(empty ? "(handempty) is missing although nothing is held"
                                              : "(handempty) is stated although a block is held");
    }
  }
  for (int a : handfull_) {
    if (Holds(bits, a) == empty) {
      return absl::InvalidArgumentError(empty ? "(handfull) is stated although nothing is held"
                                              : "(handfull) is missing although a block is held");
    }
  }
  return scene;
}

absl::StatusOr<HanoiRules> HanoiRules::For(const pddl::Domain& domain, const pddl::Problem& problem,
                                           const TaskInfo& info) {
  HanoiRules r;
  for (const Object& o : info.objects) r.objects_.push_back(o.name);
  const int no = r.objects_.size();
  auto index = [&](const std::string& name) {
    return static_cast<int>(std::find(r.objects_.begin(), r.objects_.end(), name) -
                            r.objects_.begin());
  };
  // (smaller x y): y is smaller than x.
  std::vector<std::vector<bool>> smaller(no, std::vector<bool>(no, false));
  std::vector<bool> is_disk(no, false);
  for (const Atom& a : problem.init) {
    if (a.predicate != "smaller" || a.args.size() != 2) continue;
    const int x = index(a.args[0]), y = index(a.args[1]);
    if (x >= no || y >= no) continue;
    smaller[x][y] = true;
    is_disk[y] = true;
  }
  r.disk_of_object_.assign(no, -1);
  for (int o = 0; o < no; ++o) {
    if (is_disk[o]) {
      r.disk_of_object_[o] = r.disk_object_.size();
      r.disk_object_.push_back(o);
    } else {
      r.peg_object_.push_back(o);
    }
  }
  if (r.peg_object_.empty() || r.disk_object_.empty()) {
    return absl::InvalidArgumentError(
        "hanoi needs pegs and disks: disks are the objects named as the "
        "smaller (second) argument "
        "of a (smaller ?x ?y) atom, pegs the others");
  }
  const int nd = r.disk_object_.size();
  r.rank_.assign(nd, 0);
  for (int a = 0; a < nd; ++a) {
    for (int b = 0; b < nd; ++b) {
      if (a == b) continue;
      const bool ab = smaller[r.disk_object_[a]][r.disk_object_[b]];
      const bool ba = smaller[r.disk_object_[b]][r.disk_object_[a]];
      if (ab == ba) {
        return absl::InvalidArgumentError(
            absl::StrCat("the smaller atoms must order every pair of disks exactly one "
                         "way; ",
                         r.objects_[r.disk_object_[a]], " and ", r.objects_[r.disk_object_[b]],
                         ab ? " are each smaller than the other" : " are not ordered"));
      }
      if (ab) ++r.rank_[a];  // b is smaller than a
    }
  }
  for (int a = 0; a < nd; ++a) {
    for (int b = a + 1; b < nd; ++b) {
      if (r.rank_[a] == r.rank_[b]) {
        return absl::InvalidArgumentError(absl::StrCat(
            "the smaller atoms are not transitive around ", r.objects_[r.disk_object_[a]]));
      }
    }
  }
  r.has_clear_ = domain.FindPredicate("clear") != nullptr;
  r.on_.assign(nd * no, -1);
  for (int o = 0; o < no; ++o) r.clear_.push_back(AtomIdOf(info, "clear", {r.objects_[o]}));
  for (int d = 0; d < nd; ++d) {
    for (int o = 0; o < no; ++o) {
      r.on_[d * no + o] = AtomIdOf(info, "on", {r.objects_[r.disk_object_[d]], r.objects_[o]});
    }
  }
  return r;
}

std::vector<int> HanoiRules::SceneAtoms() const {
  std::vector<int> atoms = clear_;
  atoms.insert(atoms.end(), on_.begin(), on_.end());
  return atoms;
}

absl::StatusOr<HanoiRules::Scene> HanoiRules::Read(absl::Span<const uint64_t> bits) const {
  const int nd = disk_object_.size(), no = objects_.size();
  Scene scene;
  scene.support.assign(nd, -1);
  scene.above.assign(no, -1);
  for (int d = 0; d < nd; ++d) {
    const std::string& name = objects_[disk_object_[d]];
    std::vector<std::string> names;
    for (int o = 0; o < no; ++o) {
      if (!Holds(bits, on(d, o))) continue;
      names.push_back(objects_[o]);
      scene.support[d] = o;
    }
    if (names.size() != 1) {
      return absl::InvalidArgumentError(
          names.empty() ? absl::StrCat("disk ", name, " is on nothing")
                        : absl::StrCat("disk ", name, " cannot be on ",
                                       absl::StrJoin(names, " and "), " at once"));
    }
    const int o = scene.support[d];
    if (o == disk_object_[d]) {
      return absl::InvalidArgumentError(absl::StrCat("disk ", name, " cannot be on itself"));
    }
    if (disk_of_object_[o] >= 0 && rank_[disk_of_object_[o]] < rank_[d]) {
      return absl::InvalidArgumentError(
          absl::StrCat("disk ", name, " cannot rest on the smaller disk ", objects_[o]));
    }
    if (scene.above[o] >= 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("disks ", objects_[disk_object_[scene.above[o]]], " and ", name,
                       " cannot both be on ", objects_[o]));
    }
    scene.above[o] = d;
  }
  int standing = 0;  // disks reached from the pegs: the others form a cycle
  for (int peg : peg_object_) {
    for (int d = scene.above[peg]; d >= 0 && standing <= nd; d = scene.above[disk_object_[d]]) {
      ++standing;
    }
  }
  if (standing != nd) {
    return absl::InvalidArgumentError("the on atoms form a cycle: some disks stand on no peg");
  }
  if (has_clear_) {
    for (int o = 0; o < no; ++o) {
      absl::Status s =
          CheckClear(bits, clear_[o], objects_[o], scene.above[o] < 0, " has a disk on it");
      if (!s.ok()) return s;
    }
  }
  return scene;
}

}  // namespace symbolizer::sim

#include "client/simulated_robot.h"

#include <algorithm>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/pddl/writer.h"
#include "core/util/status_macros.h"
#include "nlohmann/json.hpp"

namespace symbolizer::client {

absl::StatusOr<Disturbances> ParseDisturbances(absl::string_view spec) {
  Disturbances out;
  for (absl::string_view entry : absl::StrSplit(spec, ',', absl::SkipWhitespace())) {
    std::pair<absl::string_view, absl::string_view> kv = absl::StrSplit(entry, '=');
    double rate = 0;
    if (!absl::SimpleAtod(kv.second, &rate) || rate < 0 || rate > 1) {
      return absl::InvalidArgumentError(
          absl::StrCat("disturbance '", entry, "': give name=RATE with RATE in [0, 1]"));
    }
    if (kv.first == "slip") {
      out.slip = rate;
    } else if (kv.first == "knock") {
      out.knock = rate;
    } else if (kv.first == "noise") {
      out.noise = rate;
    } else {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown disturbance '", kv.first, "' (slip, knock, noise)"));
    }
  }
  return out;
}

absl::StatusOr<std::unique_ptr<SimulatedRobot>> SimulatedRobot::Create(SimulatorPort& simulator,
                                                                       const TaskSpec& spec,
                                                                       Disturbances disturbances,
                                                                       uint64_t seed,
                                                                       const Deadline& deadline) {
  std::unique_ptr<SimulatedRobot> robot(new SimulatedRobot(simulator, disturbances, seed));
  SYM_RETURN_IF_ERROR(robot->Become(spec, deadline));
  return robot;
}

absl::Status SimulatedRobot::Become(const TaskSpec& spec, const Deadline& deadline) {
  SYM_ASSIGN_OR_RETURN(ResetResult reset, simulator_.Reset(spec, false, deadline));
  spec_ = spec;
  info_ = std::move(reset.info);
  state_ = info_.initial;
  return absl::OkStatus();
}

absl::StatusOr<SimulatedRobot::Executed> SimulatedRobot::Execute(const GroundAction& action,
                                                                 const Deadline& deadline) {
  Executed out;
  std::optional<ActionId> id = info_.FindAction(action);
  if (Chance(disturbances_.slip) && id) {
    SYM_ASSIGN_OR_RETURN(out.disturbance, Slip(*id, deadline));
  } else if (id) {
    SYM_ASSIGN_OR_RETURN(std::optional<State> next, simulator_.Step(spec_, state_, *id, deadline));
    if (next) {
      state_ = std::move(*next);
      out.applied = true;
    }
  }
  if (Chance(disturbances_.knock)) {
    SYM_ASSIGN_OR_RETURN(std::string knocked, Knock(deadline));
    if (!knocked.empty()) {
      out.disturbance =
          out.disturbance.empty() ? knocked : absl::StrCat(out.disturbance, "; ", knocked);
    }
  }
  return out;
}

absl::StatusOr<std::string> SimulatedRobot::Slip(ActionId intended, const Deadline& deadline) {
  // Half the slips do nothing; the others do what another applicable action
  // does.
  if (Chance(0.5)) return std::string("slip: no effect");
  SYM_ASSIGN_OR_RETURN(std::unique_ptr<SuccessorGenerator> successors,
                       simulator_.Successors(spec_, deadline, nullptr));
  ExpandResult expanded;
  const std::vector<StateView> parent{state_.view()};
  SYM_RETURN_IF_ERROR(successors->Expand(parent, expanded));
  std::vector<size_t> others;
  for (size_t j = 0; j < expanded.num_successors(); ++j) {
    if (expanded.action[j] != intended) others.push_back(j);
  }
  if (others.empty()) return std::string("slip: no effect");
  const size_t j = others[std::uniform_int_distribution<size_t>(0, others.size() - 1)(random_)];
  state_ = State(expanded.successor(j));
  return absl::StrCat("slip: ", info_.actions[expanded.action[j]].ToString(), " instead");
}

absl::StatusOr<std::string> SimulatedRobot::Knock(const Deadline& deadline) {
  // The scene as the world measures it (static atoms included), with one top
  // block moved from its support to the table; the world then realises (and,
  // with physics, settles) that scene.
  SYM_ASSIGN_OR_RETURN(Observation seen, simulator_.Render(spec_, state_, deadline));
  if (!seen.truth) return std::string();
  std::vector<Atom> atoms = seen.truth->atoms;
  auto holds = [&](const Atom& a) {
    return std::find(atoms.begin(), atoms.end(), a) != atoms.end();
  };
  std::vector<Atom> candidates;
  for (const Atom& a : atoms) {
    if (a.predicate == "on" && a.args.size() == 2 && holds(Atom{"clear", {a.args[0]}}) &&
        info_.vocabulary.FindPredicate("ontable") != nullptr) {
      candidates.push_back(a);
    }
  }
  if (candidates.empty()) return std::string();
  const Atom on =
      candidates[std::uniform_int_distribution<size_t>(0, candidates.size() - 1)(random_)];
  auto scene = [&](const std::vector<Atom>& init) {
    TaskSpec out = spec_;
    out.problem_pddl = pddl::WriteProblem(info_.vocabulary.domain_name, "knocked",
                                          info_.vocabulary.WithoutConstants(info_.objects), init,
                                          info_.GoalAtoms());
    return out;
  };
  if (spec_.world == "bullet-blocks") {
    // A real impulse: the scene is laid out and settled, the block gets a push sideways (away
    // from the row of towers), and the new state is whatever Bullet settles to.
    nlohmann::json options = nlohmann::json::parse(
        spec_.options_json.empty() ? "{}" : spec_.options_json, nullptr, false);
    if (!options.is_object()) options = nlohmann::json::object();
    options["knock_block"] = on.args[0];
    options["knock_speed"] = 0.8;
    options["knock_heading_deg"] = Chance(0.5) ? 90 : -90;
    TaskSpec pushed = scene(atoms);
    pushed.options_json = options.dump();
    const std::vector<uint64_t> before = state_.bits;
    const absl::Status pushed_ok = Become(pushed, deadline);
    if (pushed_ok.ok()) {
      return state_.bits == before
                 ? absl::StrCat("knock: ", on.args[0], " pushed, stayed on ", on.args[1])
                 : absl::StrCat("knock: ", on.args[0], " pushed off ", on.args[1],
                                " by an impulse");
    }
    // A scene Bullet leaves unreadable (a block leaning on a tower): the block falls to the
    // table in a scene laid out by the world instead.
    if (!absl::IsInvalidArgument(pushed_ok)) return pushed_ok;
  }
  std::erase(atoms, on);
  atoms.push_back(Atom{"ontable", {on.args[0]}});
  atoms.push_back(Atom{"clear", {on.args[1]}});
  SYM_RETURN_IF_ERROR(Become(scene(atoms), deadline));
  return absl::StrCat("knock: ", on.args[0], " fell off ", on.args[1]);
}

absl::StatusOr<Observation> SimulatedRobot::Observe(const Deadline& deadline, std::string* noise) {
  SYM_ASSIGN_OR_RETURN(Observation seen, simulator_.Render(spec_, state_, deadline));
  if (!seen.truth || !Chance(disturbances_.noise)) return seen;
  // One wrong atom: a true one dropped, or a false one of the atom space added.
  std::vector<Atom>& atoms = seen.truth->atoms;
  std::string what;
  if (Chance(0.5) && !atoms.empty()) {
    const size_t i = std::uniform_int_distribution<size_t>(0, atoms.size() - 1)(random_);
    what = absl::StrCat("noise: ", atoms[i].ToString(), " not seen");
    atoms.erase(atoms.begin() + static_cast<std::ptrdiff_t>(i));
  } else {
    std::vector<const Atom*> absent;
    for (const Atom& a : info_.atoms) {
      if (std::find(atoms.begin(), atoms.end(), a) == atoms.end()) absent.push_back(&a);
    }
    if (absent.empty()) return seen;
    const Atom& extra =
        *absent[std::uniform_int_distribution<size_t>(0, absent.size() - 1)(random_)];
    what = absl::StrCat("noise: ", extra.ToString(), " seen");
    atoms.push_back(extra);
  }
  if (noise != nullptr) *noise = std::move(what);
  return seen;
}

}  // namespace symbolizer::client

#include "core/eval/grounding_metrics.h"

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace symbolizer::eval {
namespace {

using json = nlohmann::json;

Prf Finish(int64_t tp, int64_t recalled, int64_t predicted, int64_t truth) {
  Prf p;
  p.true_positives = tp;
  p.recalled = recalled;
  p.predicted = predicted;
  p.truth = truth;
  if (truth == 0) {
    double score = predicted == 0 ? 1.0 : 0.0;
    p.precision = p.recall = p.f1 = score;
    return p;
  }
  p.precision = predicted == 0 ? 0.0 : static_cast<double>(tp) / predicted;
  p.recall = static_cast<double>(recalled) / truth;
  p.f1 = p.precision + p.recall == 0 ? 0.0 : 2 * p.precision * p.recall / (p.precision + p.recall);
  return p;
}

Atom Lower(const Atom& a) {
  Atom out{absl::AsciiStrToLower(a.predicate), {}, a.negated};
  for (const std::string& arg : a.args) out.args.push_back(absl::AsciiStrToLower(arg));
  return out;
}

json PrfJson(const Prf& p) {
  return {{"precision", p.precision}, {"recall", p.recall},       {"f1", p.f1},
          {"tp", p.true_positives},   {"predicted", p.predicted}, {"truth", p.truth},
          {"recalled", p.recalled}};
}

json MeanJson(const MeanPrf& m) {
  return {{"precision", m.precision}, {"recall", m.recall}, {"f1", m.f1}, {"n", m.count}};
}

struct Accumulator {
  double p = 0, r = 0, f = 0;
  int64_t n = 0;
  void Add(const Prf& x) {
    p += x.precision;
    r += x.recall;
    f += x.f1;
    ++n;
  }
  MeanPrf Mean() const {
    MeanPrf m;
    m.count = n;
    if (n > 0) {
      m.precision = p / n;
      m.recall = r / n;
      m.f1 = f / n;
    }
    return m;
  }
};

struct DomainAccumulator {
  int64_t instances = 0;
  Accumulator objects, atoms, goal, objects_lenient, atoms_lenient, goal_lenient;
  void Add(const InstanceScore& s) {
    ++instances;
    objects.Add(s.objects);
    atoms.Add(s.atoms);
    objects_lenient.Add(s.objects_lenient);
    atoms_lenient.Add(s.atoms_lenient);
    if (s.has_goal) {
      goal.Add(s.goal);
      goal_lenient.Add(s.goal_lenient);
    }
  }
  DomainSummary Summary(const std::string& name) const {
    DomainSummary d;
    d.domain = name;
    d.instances = instances;
    d.objects = objects.Mean();
    d.atoms = atoms.Mean();
    d.goal = goal.Mean();
    d.objects_lenient = objects_lenient.Mean();
    d.atoms_lenient = atoms_lenient.Mean();
    d.goal_lenient = goal_lenient.Mean();
    return d;
  }
};

std::string Cell(const MeanPrf& m) { return m.count == 0 ? "-" : absl::StrFormat("%.3f", m.f1); }

}  // namespace

Prf ScoreObjects(const std::vector<Object>& predicted, const std::vector<Object>& truth,
                 Matching matching) {
  auto key = [&](const Object& o) {
    if (matching == Matching::kStrict) return std::make_pair(o.name, o.type);
    return std::make_pair(absl::AsciiStrToLower(o.name), absl::AsciiStrToLower(o.type));
  };
  std::set<std::pair<std::string, std::string>> pred, gt;
  for (const Object& o : predicted) pred.insert(key(o));
  for (const Object& o : truth) gt.insert(key(o));
  int64_t tp = 0;
  for (const auto& k : gt) tp += pred.count(k);
  return Finish(tp, tp, static_cast<int64_t>(pred.size()), static_cast<int64_t>(gt.size()));
}

Prf ScoreAtoms(const std::vector<Atom>& predicted, const std::vector<Atom>& truth,
               Matching matching) {
  bool lenient = matching == Matching::kLenient;
  std::set<Atom> pred, gt;
  for (const Atom& a : predicted) pred.insert(lenient ? Lower(a) : a);
  for (const Atom& a : truth) gt.insert(lenient ? Lower(a) : a);
  // Predicted atoms with their arguments sorted: "some permutation was predicted".
  std::set<Atom> pred_sorted;
  if (lenient) {
    for (Atom a : pred) {
      std::sort(a.args.begin(), a.args.end());
      pred_sorted.insert(std::move(a));
    }
  }
  int64_t tp = 0, recalled = 0;
  for (const Atom& a : gt) {
    if (pred.count(a) > 0) {
      ++tp;
      ++recalled;
    } else if (lenient) {
      Atom sorted = a;
      std::sort(sorted.args.begin(), sorted.args.end());
      recalled += pred_sorted.count(sorted);
    }
  }
  return Finish(tp, recalled, static_cast<int64_t>(pred.size()), static_cast<int64_t>(gt.size()));
}

InstanceScore ScoreSample(const GroundingSample& s) {
  InstanceScore out;
  out.domain = s.domain;
  out.instance = s.instance;
  out.has_goal = s.has_goal;
  out.objects = ScoreObjects(s.objects, s.truth_objects, Matching::kStrict);
  out.objects_lenient = ScoreObjects(s.objects, s.truth_objects, Matching::kLenient);
  out.atoms = ScoreAtoms(s.atoms, s.truth_atoms, Matching::kStrict);
  out.atoms_lenient = ScoreAtoms(s.atoms, s.truth_atoms, Matching::kLenient);
  if (s.has_goal) {
    out.goal = ScoreAtoms(s.goal, s.truth_goal, Matching::kStrict);
    out.goal_lenient = ScoreAtoms(s.goal, s.truth_goal, Matching::kLenient);
  }
  return out;
}

std::vector<DomainSummary> SummarizeByDomain(const std::vector<InstanceScore>& scores) {
  std::map<std::string, DomainAccumulator> by_domain;
  DomainAccumulator all;
  for (const InstanceScore& s : scores) {
    by_domain[s.domain].Add(s);
    all.Add(s);
  }
  std::vector<DomainSummary> out;
  for (const auto& [name, acc] : by_domain) out.push_back(acc.Summary(name));
  out.push_back(all.Summary("all"));
  return out;
}

std::string GroundingMarkdownTable(const std::vector<DomainSummary>& summaries) {
  std::string out =
      "| domain | n | objects F1 | atoms F1 | goal F1 | objects F1 (lenient) | "
      "atoms F1 (lenient) | goal F1 (lenient) |\n|---|---|---|---|---|---|---|---|\n";
  for (const DomainSummary& d : summaries) {
    absl::StrAppend(&out, "| ", d.domain, " | ", d.instances, " | ", Cell(d.objects), " | ",
                    Cell(d.atoms), " | ", Cell(d.goal), " | ", Cell(d.objects_lenient), " | ",
                    Cell(d.atoms_lenient), " | ", Cell(d.goal_lenient), " |\n");
  }
  return out;
}

json GroundingReportJson(const std::vector<DomainSummary>& summaries,
                         const std::vector<InstanceScore>& scores) {
  json domains = json::array();
  for (const DomainSummary& d : summaries) {
    domains.push_back({{"domain", d.domain},
                       {"instances", d.instances},
                       {"strict",
                        {{"objects", MeanJson(d.objects)},
                         {"atoms", MeanJson(d.atoms)},
                         {"goal", MeanJson(d.goal)}}},
                       {"lenient",
                        {{"objects", MeanJson(d.objects_lenient)},
                         {"atoms", MeanJson(d.atoms_lenient)},
                         {"goal", MeanJson(d.goal_lenient)}}}});
  }
  json instances = json::array();
  for (const InstanceScore& s : scores) {
    json item = {{"domain", s.domain},
                 {"instance", s.instance},
                 {"strict", {{"objects", PrfJson(s.objects)}, {"atoms", PrfJson(s.atoms)}}},
                 {"lenient",
                  {{"objects", PrfJson(s.objects_lenient)}, {"atoms", PrfJson(s.atoms_lenient)}}}};
    if (s.has_goal) {
      item["strict"]["goal"] = PrfJson(s.goal);
      item["lenient"]["goal"] = PrfJson(s.goal_lenient);
    }
    instances.push_back(std::move(item));
  }
  return {{"domains", domains}, {"instances", instances}};
}

}  // namespace symbolizer::eval

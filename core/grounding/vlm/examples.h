// In-context examples from a folder in ProDG layout (domain.pddl, problems/<stem>.pddl,
// observations/<stem>.{jpg,png,txt}, instructions/<stem>.txt): each example is an observation
// with its ground-truth objects, atoms and goal, loaded and image-encoded once. Selection is
// deterministic and never returns the query's own problem (same stem) or its image / text.
#ifndef SYMBOLIZER_CORE_GROUNDING_VLM_EXAMPLES_H_
#define SYMBOLIZER_CORE_GROUNDING_VLM_EXAMPLES_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/task/atom.h"
#include "core/task/observation.h"

namespace symbolizer::vlm {

struct Example {
  std::string problem_name;  // file stem, e.g. "problem3"
  std::string image;         // prepared (decoded, resized, re-encoded) bytes; empty for text
  std::string mime_type;
  std::string image_base64;     // of `image`, computed once
  std::string image_sha256;     // of the original file, to recognise the query's own image
  std::string text;             // text observation, when there is no image
  std::string instruction;      // goal sentence, may be empty
  std::vector<Object> objects;  // problem objects (domain constants are left out)
  std::vector<Atom> atoms;      // initial state
  std::vector<Atom> goal;       // goal literals; empty when the goal is not a conjunction
};

struct ExampleSet {
  std::string domain_name;
  std::vector<Example> examples;  // ordered by problem name
};

// NOT_FOUND when `dir` or its domain.pddl is missing, INVALID_ARGUMENT for unparsable files.
absl::StatusOr<ExampleSet> LoadExamples(const std::string& dir, int max_image_side);

// Up to `k` examples, drawn without replacement by a generator seeded with `seed` and the
// query's content, excluding `exclude_problem` and any example whose image bytes or text equal
// the query's. `need_instruction`: only examples with an instruction (goal grounding).
std::vector<const Example*> SelectExamples(const ExampleSet& set, int k, const Observation& query,
                                           absl::string_view exclude_problem, uint64_t seed,
                                           bool need_instruction);

}  // namespace symbolizer::vlm

#endif  // SYMBOLIZER_CORE_GROUNDING_VLM_EXAMPLES_H_

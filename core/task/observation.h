// What a grounder looks at: an image (encoded bytes with their MIME type) or a text description.
// An observation produced by a simulator may also carry the ground truth it was rendered from;
// only the offline `oracle` grounder reads it, a VLM never sees it.
#ifndef SYMBOLIZER_CORE_TASK_OBSERVATION_H_
#define SYMBOLIZER_CORE_TASK_OBSERVATION_H_

#include <optional>
#include <string>
#include <vector>

#include "core/task/atom.h"

namespace symbolizer {

struct GroundTruth {
  std::vector<Object> objects;
  std::vector<Atom> atoms;  // atoms that hold
  std::vector<Atom> goal;   // goal literals, when the scene comes with a goal
  // The instruction `goal` is the meaning of; empty when the goal is only the scene's own.
  std::string goal_text;
};

struct Observation {
  std::string image;      // encoded image bytes (PNG or JPEG), empty for text observations
  std::string mime_type;  // "image/png", "image/jpeg"; empty for text
  std::string text;       // text description, empty for image observations
  std::optional<GroundTruth> truth;

  bool has_image() const { return !image.empty(); }
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_TASK_OBSERVATION_H_

// Builds a Grounder from a GrounderConfig, so servers, the CLI and the evaluation choose a
// backend by name: "oracle" (exact ground truth), "noisy" (ground truth with seeded noise) or
// "vlm" (a vision-language model over HTTP, when this build has core/grounding/vlm).
#ifndef SYMBOLIZER_CORE_GROUNDING_GROUNDER_FACTORY_H_
#define SYMBOLIZER_CORE_GROUNDING_GROUNDER_FACTORY_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"

namespace symbolizer {

// INVALID_ARGUMENT for an unknown backend or bad settings; UNIMPLEMENTED for "vlm" in a build
// without the VLM backend.
absl::StatusOr<std::unique_ptr<Grounder>> MakeGrounder(const GrounderConfig& config);

// The backend names MakeGrounder accepts in this build.
std::vector<std::string> GrounderBackends();

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_GROUNDING_GROUNDER_FACTORY_H_

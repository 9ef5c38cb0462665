// The grounding backends by name, so servers, the CLI and the evaluation choose one from a
// GrounderConfig: "oracle" (exact ground truth), "noisy" (ground truth with seeded noise) or
// "vlm" (a vision-language model over HTTP). A library of its own (sym_grounders), above both
// the Grounder interface and the VLM backend, so neither links the other.
#ifndef SYMBOLIZER_CORE_GROUNDING_GROUNDER_FACTORY_H_
#define SYMBOLIZER_CORE_GROUNDING_GROUNDER_FACTORY_H_

#include <memory>

#include "absl/status/statusor.h"
#include "core/grounding/grounder.h"
#include "core/grounding/grounder_config.h"
#include "core/registry/registry.h"

namespace symbolizer {

using GrounderRegistry = Registry<Grounder, const GrounderConfig&>;
const GrounderRegistry& GrounderBackends();

// The backend config.backend names. INVALID_ARGUMENT for an unknown backend or bad settings.
absl::StatusOr<std::unique_ptr<Grounder>> MakeGrounder(const GrounderConfig& config);

// What the grounder MakeGrounder(config) builds uses: the fields of its backend only.
// INVALID_ARGUMENT where MakeGrounder would refuse the provider.
absl::StatusOr<GrounderDescription> DescribeGrounder(const GrounderConfig& config);

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_GROUNDING_GROUNDER_FACTORY_H_

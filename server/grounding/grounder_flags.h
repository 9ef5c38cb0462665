// Command-line flags that choose and configure a grounding backend (GrounderConfig), shared by
// symbolizer-grounder and the embedded mode of the `symbolizer` CLI.
#ifndef SYMBOLIZER_SERVER_GROUNDING_GROUNDER_FLAGS_H_
#define SYMBOLIZER_SERVER_GROUNDING_GROUNDER_FLAGS_H_

#include "absl/flags/declare.h"
#include "core/grounding/grounder_config.h"

namespace symbolizer::server {

// The config the --backend, --noise_* and --vlm_* flags describe.
GrounderConfig GrounderConfigFromFlags();

}  // namespace symbolizer::server

#endif  // SYMBOLIZER_SERVER_GROUNDING_GROUNDER_FLAGS_H_

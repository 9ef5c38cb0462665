#include "core/grounding/grounder_factory.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/grounding/oracle_grounder.h"
#include "core/util/status_macros.h"

#if HAVE_SYM_VLM
#include "core/grounding/vlm/vlm_grounder.h"
#endif

namespace symbolizer {

std::vector<std::string> GrounderBackends() {
  std::vector<std::string> names{"noisy", "oracle"};
#if HAVE_SYM_VLM
  names.push_back("vlm");
#endif
  return names;
}

absl::StatusOr<std::unique_ptr<Grounder>> MakeGrounder(const GrounderConfig& config) {
  if (config.backend == "oracle") {
    return std::unique_ptr<Grounder>(std::make_unique<OracleGrounder>());
  }
  if (config.backend == "noisy") {
    SYM_RETURN_IF_ERROR(OracleGrounder::Validate(config.noise));
    return std::unique_ptr<Grounder>(std::make_unique<OracleGrounder>(config.noise));
  }
  if (config.backend == "vlm") {
#if HAVE_SYM_VLM
    return MakeVlmGrounder(config.vlm);
#else
    return absl::UnimplementedError("this build has no VLM grounding backend (core/grounding/vlm)");
#endif
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown grounding backend '", config.backend,
                                                 "'; known: oracle, noisy, vlm"));
}

}  // namespace symbolizer

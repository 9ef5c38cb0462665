#include "core/grounding/grounder_factory.h"

#include "core/grounding/oracle_grounder.h"
#include "core/grounding/vlm/provider.h"
#include "core/grounding/vlm/vlm_grounder.h"
#include "core/util/status_macros.h"

namespace symbolizer {

const GrounderRegistry& GrounderBackends() {
  static const GrounderRegistry* const registry = [] {
    auto* r = new GrounderRegistry("grounding backend");
    r->Add({"oracle",
            "exact ground truth of the simulator's state (offline, no model)",
            {},
            [](const Options&, const GrounderConfig&) -> absl::StatusOr<std::unique_ptr<Grounder>> {
              return std::make_unique<OracleGrounder>();
            }});
    r->Add(
        {"noisy",
         "ground truth with seeded atom drops and spurious atoms (--noise_* flags)",
         {},
         [](const Options&, const GrounderConfig& c) -> absl::StatusOr<std::unique_ptr<Grounder>> {
           SYM_RETURN_IF_ERROR(OracleGrounder::Validate(c.noise));
           return std::make_unique<OracleGrounder>(c.noise);
         }});
    r->Add({"vlm",
            "a vision-language model by structured output (--vlm_* flags; `symbolizer providers`)",
            {},
            [](const Options&, const GrounderConfig& c) { return MakeVlmGrounder(c.vlm); }});
    return r;
  }();
  return *registry;
}

absl::StatusOr<std::unique_ptr<Grounder>> MakeGrounder(const GrounderConfig& config) {
  return GrounderBackends().Create(config.backend, {}, config);
}

absl::StatusOr<GrounderDescription> DescribeGrounder(const GrounderConfig& config) {
  SYM_RETURN_IF_ERROR(GrounderBackends().Get(config.backend).status());
  GrounderDescription out;
  out.backend = config.backend;
  if (config.backend == "noisy") out.noise = config.noise;
  if (config.backend == "vlm") {
    SYM_ASSIGN_OR_RETURN(out.provider, vlm::ResolveProviderName(config.vlm));
    out.model = config.vlm.model;
    out.base_url = config.vlm.base_url;
  }
  return out;
}

}  // namespace symbolizer

// How to build a Grounder: which backend, and its settings. Filled from server flags, CLI flags
// or an evaluation config; MakeGrounder (grounder_factory.h) turns it into a Grounder.
#ifndef SYMBOLIZER_CORE_GROUNDING_GROUNDER_CONFIG_H_
#define SYMBOLIZER_CORE_GROUNDING_GROUNDER_CONFIG_H_

#include <cstdint>
#include <string>
#include <utility>

#include "absl/strings/string_view.h"

namespace symbolizer {

struct NoiseConfig {
  double drop_atom_rate = 0;      // probability that a true atom is dropped
  double spurious_atom_rate = 0;  // expected spurious atoms per true atom (well-typed, false)
  uint64_t seed = 0;
  // false: the noise is a pure function of (seed, observation content): the same image is
  // always misread the same way. true: every look draws afresh, as a camera's new frame does:
  // the k-th grounding of one observation content always gets the k-th draw (reruns stay
  // identical), so looking twice at an unchanged state is two independent readings.
  bool fresh_looks = false;
};

struct VlmConfig {
  std::string provider = "openai";  // a name in vlm::ProviderRegistry()
  std::string base_url;             // openai: root ending in /v1; gemini: API root
  std::string model;
  std::string api_key_env;   // env var holding the key; empty: provider default
  std::string api_key_file;  // or a file holding it
  double temperature = 0;
  int64_t seed = 0;
  double timeout_seconds = 60;
  // Observation images declaring more pixels are refused before they are decoded. 16 MP (4096 x
  // 4096) holds any camera frame; a decode of that size allocates 48 MB.
  int64_t max_image_pixels = int64_t{4096} * 4096;
  int max_tokens = 4096;
  int max_retries = 4;
  std::string examples_dir;  // ProDG-layout folder of in-context examples
  int num_examples = 0;
  std::string cache_dir;  // content-addressed reply cache; empty: off
  // "off", "record" (read+write), "replay" (read only; miss = error)
  std::string cache_mode = "off";
};

// The --vlm_* flag (one a VlmConfig field) a short spelling stands for, as `symbolizer ground`
// and `symbolizer-eval` take them ("base_url" for vlm_base_url), or "" for any other name. The
// seed has none here: eval's --seed is its own.
inline absl::string_view VlmFlagForShortName(absl::string_view name) {
  static constexpr std::pair<absl::string_view, absl::string_view> kShortNames[] = {
      {"examples", "vlm_examples_dir"},
      {"num_examples", "vlm_num_examples"},
      {"provider", "vlm_provider"},
      {"base_url", "vlm_base_url"},
      {"model", "vlm_model"},
      {"temperature", "vlm_temperature"},
      {"timeout", "vlm_timeout"},
      {"max_tokens", "vlm_max_tokens"},
      {"max_retries", "vlm_max_retries"},
      {"cache_dir", "vlm_cache_dir"},
      {"cache_mode", "vlm_cache_mode"},
      {"api_key_env", "vlm_api_key_env"},
      {"api_key_file", "vlm_api_key_file"}};
  for (const auto& [short_name, flag] : kShortNames) {
    if (name == short_name) return flag;
  }
  return "";
}

struct GrounderConfig {
  std::string backend = "oracle";  // a name in GrounderBackends()
  NoiseConfig noise;               // for "noisy"
  VlmConfig vlm;                   // for "vlm"
};

// What a grounder uses, as the grounding service's Describe answers: never a key.
struct GrounderDescription {
  std::string backend;
  std::string provider;  // "vlm": the wire format, resolved (see vlm::ResolveProviderName)
  std::string model;     // "vlm"
  std::string base_url;  // "vlm"
  NoiseConfig noise;     // "noisy"
};

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_GROUNDING_GROUNDER_CONFIG_H_

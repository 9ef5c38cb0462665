#include "server/grounding/grounder_flags.h"

#include <string>

#include "absl/flags/flag.h"

ABSL_FLAG(std::string, backend, "oracle", "grounding backend (`symbolizer grounders` lists them)");
ABSL_FLAG(double, noise_drop, 0, "noisy backend: probability that a true atom is dropped");
ABSL_FLAG(double, noise_spurious, 0, "noisy backend: expected spurious atoms per true atom");
ABSL_FLAG(uint64_t, noise_seed, 0, "noisy backend: seed of the noise");
ABSL_FLAG(std::string, vlm_provider, "openai",
          "vlm backend: wire format (`symbolizer providers` lists them)");
ABSL_FLAG(std::string, vlm_base_url, "", "vlm backend: API root (openai: ending in /v1)");
ABSL_FLAG(std::string, vlm_model, "", "vlm backend: model name");
ABSL_FLAG(std::string, vlm_api_key_env, "", "vlm backend: env var holding the API key");
ABSL_FLAG(std::string, vlm_api_key_file, "", "vlm backend: file holding the API key");
ABSL_FLAG(double, vlm_temperature, 0, "vlm backend: sampling temperature");
ABSL_FLAG(int64_t, vlm_seed, 0, "vlm backend: sampling seed");
ABSL_FLAG(double, vlm_timeout, 60, "vlm backend: per-request timeout in seconds");
ABSL_FLAG(int, vlm_max_tokens, 4096, "vlm backend: completion token limit");
ABSL_FLAG(int, vlm_max_retries, 4, "vlm backend: retries of failed requests");
ABSL_FLAG(std::string, vlm_examples_dir, "", "vlm backend: ProDG-layout in-context examples");
ABSL_FLAG(int, vlm_num_examples, 0, "vlm backend: in-context examples per prompt");
ABSL_FLAG(std::string, vlm_cache_dir, "", "vlm backend: reply cache folder");
ABSL_FLAG(std::string, vlm_cache_mode, "off", "vlm backend: reply cache off, record or replay");
ABSL_FLAG(int64_t, vlm_max_image_pixels, symbolizer::VlmConfig{}.max_image_pixels,
          "vlm backend: observation images declaring more pixels are refused undecoded");

namespace symbolizer::server {

GrounderConfig GrounderConfigFromFlags() {
  GrounderConfig config;
  config.backend = absl::GetFlag(FLAGS_backend);
  config.noise.drop_atom_rate = absl::GetFlag(FLAGS_noise_drop);
  config.noise.spurious_atom_rate = absl::GetFlag(FLAGS_noise_spurious);
  config.noise.seed = absl::GetFlag(FLAGS_noise_seed);
  config.vlm.provider = absl::GetFlag(FLAGS_vlm_provider);
  config.vlm.base_url = absl::GetFlag(FLAGS_vlm_base_url);
  config.vlm.model = absl::GetFlag(FLAGS_vlm_model);
  config.vlm.api_key_env = absl::GetFlag(FLAGS_vlm_api_key_env);
  config.vlm.api_key_file = absl::GetFlag(FLAGS_vlm_api_key_file);
  config.vlm.temperature = absl::GetFlag(FLAGS_vlm_temperature);
  config.vlm.seed = absl::GetFlag(FLAGS_vlm_seed);
  config.vlm.timeout_seconds = absl::GetFlag(FLAGS_vlm_timeout);
  config.vlm.max_tokens = absl::GetFlag(FLAGS_vlm_max_tokens);
  config.vlm.max_retries = absl::GetFlag(FLAGS_vlm_max_retries);
  config.vlm.examples_dir = absl::GetFlag(FLAGS_vlm_examples_dir);
  config.vlm.num_examples = absl::GetFlag(FLAGS_vlm_num_examples);
  config.vlm.cache_dir = absl::GetFlag(FLAGS_vlm_cache_dir);
  config.vlm.cache_mode = absl::GetFlag(FLAGS_vlm_cache_mode);
  config.vlm.max_image_pixels = absl::GetFlag(FLAGS_vlm_max_image_pixels);
  return config;
}

}  // namespace symbolizer::server

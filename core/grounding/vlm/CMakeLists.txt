# VLM grounding backend: schemas, providers over libcurl, prompt examples, reply cache. The only
# library that links libcurl.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(sym_vlm
  http_transport.cc schema.cc provider.cc image.cc reply_cache.cc vlm_client.cc
  reply_parser.cc examples.cc prompts.cc planning.cc vlm_grounder.cc)
target_link_libraries(sym_vlm PUBLIC
  sym_grounding sym_registry sym_task sym_pddl nlohmann_json::nlohmann_json
  absl::status absl::statusor absl::strings absl::time
  PRIVATE CURL::libcurl OpenSSL::Crypto sym_image opencv_core opencv_imgproc)

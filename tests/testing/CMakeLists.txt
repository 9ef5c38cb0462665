# Shared test helpers (headers here are included directly) and the one fake: a loopback HTTP
# server speaking the hosted VLMs' wire formats, for the tests that cannot reach a real one.
add_library(sym_fake_vlm_server STATIC fake_vlm_server.cc)
target_link_libraries(sym_fake_vlm_server PUBLIC absl::strings absl::time Threads::Threads)

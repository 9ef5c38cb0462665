// The files a TLS endpoint is configured with (PEM CA, certificate chain and key, a bearer
// token), read the one way both ends read them: the client's channel security
// (client/channel.h) and the server's credentials (server/common/credentials.h). Which
// combinations make sense differs between the two ends; each checks that before reading.
#ifndef SYMBOLIZER_CORE_UTIL_TLS_FILES_H_
#define SYMBOLIZER_CORE_UTIL_TLS_FILES_H_

#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/string_view.h"
#include "core/util/file_io.h"

namespace symbolizer {

// Paths; an empty one is not read.
struct TlsFiles {
  std::string ca_file;     // PEM CA(s) that sign the peer's certificate
  std::string cert_file;   // PEM certificate chain of this end
  std::string key_file;    // PEM private key of that certificate
  std::string token_file;  // a bearer token
};

// Contents; empty for a path not given.
struct TlsMaterial {
  std::string ca;
  std::string cert_chain;
  std::string private_key;
  std::string token;  // without surrounding whitespace (a trailing newline is not part of it)
};

// INVALID_ARGUMENT naming the file when one cannot be read or is empty. `ca_what` names the CA
// file in messages ("TLS CA", "TLS client CA").
inline absl::StatusOr<TlsMaterial> ReadTlsFiles(const TlsFiles& files,
                                                absl::string_view ca_what = "TLS CA") {
  TlsMaterial out;
  struct Read {
    const std::string& path;
    absl::string_view what;
    std::string& contents;
  };
  const Read reads[] = {{files.ca_file, ca_what, out.ca},
                        {files.cert_file, "TLS certificate", out.cert_chain},
                        {files.key_file, "TLS key", out.private_key},
                        {files.token_file, "auth token", out.token}};
  for (const Read& r : reads) {
    if (r.path.empty()) continue;
    absl::StatusOr<std::string> read = ReadNonEmptyFile(r.path, r.what);
    if (!read.ok()) return read.status();
    r.contents = *std::move(read);
  }
  out.token = std::string(absl::StripAsciiWhitespace(out.token));
  return out;
}

}  // namespace symbolizer

#endif  // SYMBOLIZER_CORE_UTIL_TLS_FILES_H_

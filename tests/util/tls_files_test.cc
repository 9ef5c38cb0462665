// The one reader of TLS and token files, on real files in a scratch folder.
#include "core/util/tls_files.h"

#include <filesystem>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace symbolizer {
namespace {

namespace fs = std::filesystem;

class TlsFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / "tls_files_test";
    fs::create_directories(dir_);
  }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    EXPECT_TRUE(WriteFile(path, text).ok());
    return path;
  }
  fs::path dir_;
};

TEST_F(TlsFilesTest, ReadsWhatIsNamedAndStripsTheToken) {
  TlsFiles files;
  files.cert_file = Write("cert.pem", "CERT\n");
  files.key_file = Write("key.pem", "KEY\n");
  files.token_file = Write("token.txt", "  s3cret\n\n");
  absl::StatusOr<TlsMaterial> read = ReadTlsFiles(files);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->ca, "");  // not named, not read
  EXPECT_EQ(read->cert_chain, "CERT\n");
  EXPECT_EQ(read->private_key, "KEY\n");
  EXPECT_EQ(read->token, "s3cret");
}

TEST_F(TlsFilesTest, MissingOrEmptyFilesAreInvalidArgumentsNamingTheFile) {
  TlsFiles missing;
  missing.ca_file = (dir_ / "nope.pem").string();
  absl::StatusOr<TlsMaterial> read = ReadTlsFiles(missing, "TLS client CA");
  EXPECT_EQ(read.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(read.status().message(), ::testing::HasSubstr("TLS client CA"));
  EXPECT_THAT(read.status().message(), ::testing::HasSubstr("nope.pem"));

  TlsFiles empty;
  empty.token_file = Write("empty.txt", " \n");
  read = ReadTlsFiles(empty);
  EXPECT_EQ(read.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(read.status().message(), ::testing::HasSubstr("auth token file"));
}

}  // namespace
}  // namespace symbolizer

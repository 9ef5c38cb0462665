// Test inputs: whole files (a test fails, rather than reading "", when one cannot be read) and
// paths into the shared development data (../shared/data).
#ifndef SYMBOLIZER_TESTS_TESTING_TEST_FILES_H_
#define SYMBOLIZER_TESTS_TESTING_TEST_FILES_H_

#include <string>

#include "core/util/file_io.h"
#include "gtest/gtest.h"
#include "tests/testing/test_files.h"

namespace symbolizer {

inline std::string ReadTestFile(const std::string& path) {
  absl::StatusOr<std::string> bytes = ReadFile(path);
  if (!bytes.ok()) {
    ADD_FAILURE() << bytes.status();
    return "";
  }
  return *std::move(bytes);
}

// SharedDataPath("pddlgym/blocks.pddl") -> ".../shared/data/pddlgym/blocks.pddl".
inline std::string SharedDataPath(const std::string& relative) {
  return std::string(SYMBOLIZER_SHARED_DIR) + "/data/" + relative;
}

}  // namespace symbolizer

#endif  // SYMBOLIZER_TESTS_TESTING_TEST_FILES_H_

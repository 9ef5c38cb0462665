// Running a real binary from a test, as a user runs it: its exit code, stdout and stderr.
#ifndef SYMBOLIZER_TESTS_TESTING_COMMAND_H_
#define SYMBOLIZER_TESTS_TESTING_COMMAND_H_

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "gtest/gtest.h"
#include "tests/testing/test_files.h"

namespace symbolizer {

struct CommandRun {
  int exit_code = -1;  // -1 when the command could not run or did not exit normally
  std::string out, err;
};

// Runs `command` through the shell; stderr goes through a file in the test's temp folder.
inline CommandRun RunCommand(const std::string& command) {
  const std::string err_path =
      ::testing::TempDir() + "/command_stderr_" + std::to_string(getpid()) + ".txt";
  CommandRun run;
  FILE* pipe = popen((command + " 2>" + err_path).c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.err = ReadTestFile(err_path);
  return run;
}

}  // namespace symbolizer

#endif  // SYMBOLIZER_TESTS_TESTING_COMMAND_H_

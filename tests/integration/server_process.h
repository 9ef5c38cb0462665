// Test helper: runs a service binary as a child process with --listen 127.0.0.1:0, reads the
// "<name> listening on HOST:PORT" line it prints to stderr, and stops it with SIGTERM.
#ifndef SYMBOLIZER_TESTS_INTEGRATION_SERVER_PROCESS_H_
#define SYMBOLIZER_TESTS_INTEGRATION_SERVER_PROCESS_H_

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace symbolizer::testing {

class ServerProcess {
 public:
  ServerProcess() = default;
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  ~ServerProcess() { Kill(); }

  // Starts `binary` with `args` plus --listen 127.0.0.1:0 and waits (up to 30 s) for its address.
  bool Start(const std::string& binary, std::vector<std::string> args) {
    int fds[2];
    if (pipe(fds) != 0) return false;
    args.insert(args.begin(), {binary, "--listen", "127.0.0.1:0"});
    pid_ = fork();
    if (pid_ < 0) return false;
    if (pid_ == 0) {
      dup2(fds[1], 2);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(binary.c_str(), argv.data());
      _exit(127);
    }
    close(fds[1]);
    stderr_ = fdopen(fds[0], "r");
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    char line[4096];
    while (std::chrono::steady_clock::now() < give_up && stderr_ != nullptr &&
           std::fgets(line, sizeof(line), stderr_) != nullptr) {
      std::string text(line);
      log_ += text;
      const std::string marker = " listening on ";
      if (size_t at = text.find(marker); at != std::string::npos) {
        address_ = text.substr(at + marker.size());
        while (!address_.empty() && (address_.back() == '\n' || address_.back() == '\r')) {
          address_.pop_back();
        }
        // Keep draining stderr so the child never blocks on a full pipe.
        drain_ = std::thread([f = stderr_] {
          char buffer[4096];
          while (std::fgets(buffer, sizeof(buffer), f) != nullptr) {
          }
        });
        return true;
      }
    }
    return false;
  }

  const std::string& address() const { return address_; }
  const std::string& log() const { return log_; }
  pid_t pid() const { return pid_; }

  // Hangs the process (SIGSTOP: its connections stay up, nothing answers) and returns once every
  // thread of it has stopped. kill() only queues the signal: a thread busy on another core can
  // still answer a call for a few milliseconds, which made "the stalled replica" reply on a
  // loaded machine.
  bool Pause() {
    if (pid_ <= 0 || kill(pid_, SIGSTOP) != 0) return false;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < give_up) {
      if (AllThreadsStopped()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
  void Resume() {
    if (pid_ > 0) kill(pid_, SIGCONT);
  }
  // Whether the process has not exited (a crash included).
  bool Running() { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }

  // SIGTERM, then the exit code (or -1 if it did not exit within 20 s, after which it is killed).
  int Terminate() {
    if (pid_ <= 0) return -1;
    kill(pid_, SIGTERM);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    int status = 0;
    while (std::chrono::steady_clock::now() < give_up) {
      pid_t done = waitpid(pid_, &status, WNOHANG);
      if (done == pid_) {
        pid_ = -1;
        Close();
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    Kill();
    return -1;
  }

  void Kill() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
    Close();
  }

 private:
  // Whether /proc says every thread is stopped ("T" in its stat line, after the command name).
  bool AllThreadsStopped() const {
    std::error_code error;
    const std::filesystem::path tasks = "/proc/" + std::to_string(pid_) + "/task";
    for (const auto& task : std::filesystem::directory_iterator(tasks, error)) {
      std::ifstream stat(task.path() / "stat");
      std::string line;
      std::getline(stat, line);
      const size_t name_end = line.rfind(')');
      if (name_end == std::string::npos || name_end + 2 >= line.size()) continue;  // thread gone
      if (line[name_end + 2] != 'T' && line[name_end + 2] != 't') return false;
    }
    return !error;
  }

  void Close() {
    if (drain_.joinable()) drain_.join();
    if (stderr_ != nullptr) {
      std::fclose(stderr_);
      stderr_ = nullptr;
    }
  }

  pid_t pid_ = -1;
  FILE* stderr_ = nullptr;
  std::thread drain_;
  std::string address_;
  std::string log_;
};

}  // namespace symbolizer::testing

#endif  // SYMBOLIZER_TESTS_INTEGRATION_SERVER_PROCESS_H_

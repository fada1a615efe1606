// Starts a program of ours (turntable-sim, socat) for an integration test, reads the line it
// prints when ready, and kills it when the test ends, whatever happens in between.
#pragma once
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace phenorig::testing {

class ChildProcess {
 public:
  explicit ChildProcess(std::vector<std::string> argv) {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    close(out[1]);
    stdout_ = fdopen(out[0], "r");
  }
  ~ChildProcess() { Kill(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // The first line on stdout (blocks until the child prints it or exits).
  std::string ReadLine() {
    char buf[512];
    if (stdout_ == nullptr || std::fgets(buf, sizeof buf, stdout_) == nullptr) return "";
    return buf;
  }
  // SIGKILL at once, as a crash or a power cut would end it.
  void KillHard() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    if (stdout_ != nullptr) fclose(stdout_), stdout_ = nullptr;
  }
  // Sends SIGTERM, then SIGKILL if it lingers past `patience_s`; returns the wait status.
  int Kill(double patience_s = 1.0) {
    if (pid_ <= 0) return -1;
    kill(pid_, SIGTERM);
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(patience_s);
    while (waitpid(pid_, &status, WNOHANG) != pid_) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
    if (stdout_ != nullptr) fclose(stdout_), stdout_ = nullptr;
    return status;
  }

 private:
  pid_t pid_ = -1;
  FILE* stdout_ = nullptr;
};

// turntable-sim on an ephemeral loopback port; port() is what it bound.
class TurntableSim {
 public:
  explicit TurntableSim(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {PHENORIG_BIN_DIR "/turntable-sim", "--modbus-tcp", "127.0.0.1:0"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    process_.emplace(argv);
    const std::string line = process_->ReadLine();
    std::smatch m;
    if (std::regex_search(line, m, std::regex(R"(127\.0\.0\.1:(\d+))"))) port_ = std::stoi(m[1]);
  }
  int port() const { return port_; }
  std::string url() const { return "tcp://127.0.0.1:" + std::to_string(port_); }

 private:
  std::optional<ChildProcess> process_;
  int port_ = 0;
};

}  // namespace phenorig::testing

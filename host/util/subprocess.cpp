#include "subprocess.hpp"

#include <sys/prctl.h>
#include <sys/wait.h>

#include <csignal>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>

namespace phenorig {

std::string FindExecutable(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

Result<ProcessResult> RunProcess(const std::vector<std::string>& argv, const std::string& log_path,
                                 const std::function<void(const std::string&)>& on_line) {
  if (argv.empty()) return Fail(ErrorCode::kInvalidArgument, "RunProcess: no program");
  std::ofstream log(log_path, std::ios::app);
  if (!log) return Fail(ErrorCode::kIo, log_path + ": cannot write the log (" + std::strerror(errno) + ")");
  log << "$";
  for (const auto& a : argv) log << " " << a;
  log << "\n";
  int fds[2];
  if (pipe(fds) != 0) return Fail(ErrorCode::kIo, "cannot create a pipe: " + std::string(std::strerror(errno)));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return Fail(ErrorCode::kIo, "cannot start " + argv[0] + ": " + std::strerror(errno));
  if (pid == 0) {
    // The program dies with us: a job cancelled (or a daemon killed) leaves no COLMAP behind.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(125);
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    execvp(args[0], args.data());
    std::fprintf(stderr, "cannot run %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  ProcessResult result;
  std::deque<std::string> tail;
  std::string pending;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    pending.append(buf, static_cast<size_t>(n));
    for (size_t eol; (eol = pending.find_first_of("\r\n")) != std::string::npos;) {
      std::string line = pending.substr(0, eol);
      pending.erase(0, eol + 1);
      if (line.empty()) continue;
      log << line << "\n";
      if (on_line) on_line(line);
      tail.push_back(line);
      if (tail.size() > 5) tail.pop_front();
    }
  }
  close(fds[0]);
  if (!pending.empty()) {
    log << pending << "\n";
    tail.push_back(pending);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  for (const auto& l : tail) result.last_lines += (result.last_lines.empty() ? "" : " | ") + l;
  log << "exit " << result.exit_code << "\n";
  return result;
}

}  // namespace phenorig

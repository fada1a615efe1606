#include "local_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

namespace phenorig::jobs {

const char* RunStateName(RunState s) {
  switch (s) {
    case RunState::kPending: return "pending";
    case RunState::kRunning: return "running";
    case RunState::kSucceeded: return "succeeded";
    case RunState::kFailed: return "failed";
    case RunState::kCancelled: return "cancelled";
  }
  return "?";
}

LocalRunner::LocalRunner(std::string phenorig, int slots, double grace_s)
    : phenorig_(std::move(phenorig)), slots_(slots), grace_s_(grace_s) {}

LocalRunner::~LocalRunner() {
  std::vector<pid_t> running;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [pid, status] : children_)
      if (!IsFinished(status.state)) running.push_back(pid);
  }
  for (pid_t pid : running) (void)Cancel(std::to_string(pid));
}

Result<std::string> LocalRunner::Submit(const JobSpec& spec) {
  auto written = WriteSpecFile(spec, SpecPath(spec));
  if (!written) return tl::unexpected(written.error());
  const std::string spec_path = *written;
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return Fail(ErrorCode::kIo, "cannot start a job process: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(125);  // the daemon died between fork and prctl
    const int log = open(spec.log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    const int null = open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (log < 0 || null < 0 || chdir(spec.workdir.c_str()) != 0) _exit(126);
    dup2(null, STDIN_FILENO);
    dup2(log, STDOUT_FILENO);
    dup2(log, STDERR_FILENO);
    // Signals the daemon blocks (it takes SIGTERM on a thread of its own) must reach the job.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execl(phenorig_.c_str(), phenorig_.c_str(), "job", "exec", spec_path.c_str(), static_cast<char*>(nullptr));
    dprintf(STDERR_FILENO, "cannot run %s: %s\n", phenorig_.c_str(), std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);  // also here, so the group exists before anyone signals it
  std::lock_guard<std::mutex> lock(mutex_);
  children_[pid] = {RunState::kRunning, 0, "", false};
  return std::to_string(pid);
}

Result<RunStatus> LocalRunner::Status(const std::string& id) {
  const pid_t pid = static_cast<pid_t>(std::stol(id));
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = children_.find(pid);
  if (it == children_.end()) return Fail(ErrorCode::kInvalidArgument, "no local job process " + id);
  if (IsFinished(it->second.state)) return it->second;
  int status = 0;
  const pid_t r = waitpid(pid, &status, WNOHANG);
  if (r == 0) return it->second;
  if (r < 0) {
    it->second = {RunState::kFailed, -1, "lost track of the job's process: " + std::string(std::strerror(errno)), true};
  } else if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    it->second = code == 0 ? RunStatus{RunState::kSucceeded, 0, "", false}
                           : RunStatus{RunState::kFailed, code, "exit status " + std::to_string(code), false};
  } else {
    const int sig = WTERMSIG(status);
    it->second = {RunState::kFailed, 128 + sig, std::string("killed by signal ") + strsignal(sig), true};
  }
  kill(-pid, SIGKILL);  // whatever of its group is left
  return it->second;
}

Result<void> LocalRunner::Cancel(const std::string& id) {
  const pid_t pid = static_cast<pid_t>(std::stol(id));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = children_.find(pid);
    if (it == children_.end()) return Fail(ErrorCode::kInvalidArgument, "no local job process " + id);
    if (IsFinished(it->second.state)) return {};
  }
  kill(-pid, SIGTERM);
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s_);
  pid_t r = 0;
  while ((r = waitpid(pid, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(-pid, SIGKILL);  // the leader's stragglers, or the leader itself past the grace period
  if (r == 0) waitpid(pid, &status, 0);
  std::lock_guard<std::mutex> lock(mutex_);
  children_[pid] = {RunState::kCancelled, -1, "cancelled", false};
  return {};
}

}  // namespace phenorig::jobs

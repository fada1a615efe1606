// Helpers for the tests that run phenorigd and rig-sim as processes: a rig file on its own port,
// the daemon started and waited for, the CLI run against it, rig-sim with a plant, and waiting
// for a scan to reach a state.
#pragma once
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"

namespace phenorig::daemon_harness {
namespace fs = std::filesystem;
using nlohmann::json;

// A copy of rigs/sim.toml whose turntable listens on `port`.
inline std::string RigFile(const std::string& dir, int port) {
  std::ifstream in(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  std::stringstream s;
  s << in.rdbuf();
  const std::string rig = std::regex_replace(s.str(), std::regex(R"(tcp://127\.0\.0\.1:1502)"), "tcp://127.0.0.1:" + std::to_string(port));
  const std::string path = dir + "/rig.toml";
  std::ofstream(path) << rig;
  return path;
}

struct Daemon {
  std::optional<testing::ChildProcess> process;
  int port;
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port); }

  Daemon(const std::string& rig, const std::string& data, int p, std::vector<std::string> extra = {}) : port(p) {
    Start(rig, data, extra);
  }
  void Start(const std::string& rig, const std::string& data, const std::vector<std::string>& extra) {
    std::vector<std::string> argv = {PHENORIG_BIN_DIR "/phenorigd", "--rig", rig, "--data", data, "--listen",
                                     "127.0.0.1:" + std::to_string(port)};
    // Without COLMAP's sparse stage unless the test asks for it: the daemon's tests are about the daemon.
    if (std::find(extra.begin(), extra.end(), "--sparse") == extra.end()) argv.insert(argv.end(), {"--sparse", "none"});
    argv.insert(argv.end(), extra.begin(), extra.end());
    process.emplace(argv);
    httplib::Client c(url());
    for (int i = 0; i < 100; ++i) {
      if (auto r = c.Get("/api/status")) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
};

inline std::string TempDir(const std::string& name) {
  // Normalised (TempDir ends in '/'), as the daemon names its folders in jobs' command lines.
  const std::string dir = fs::path(::testing::TempDir() + "/daemon_" + name).lexically_normal().string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Runs the phenorig CLI against the daemon; its standard output.
inline std::string Cli(const Daemon& d, const std::string& args, int* rc = nullptr) {
  const std::string cmd = "PHENORIG_URL=" + d.url() + " " PHENORIG_BIN_DIR "/phenorig " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = p != nullptr ? pclose(p) : -1;
  if (rc != nullptr) *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

struct RigSimProcess {
  testing::ChildProcess process;
  explicit RigSimProcess(const std::string& rig, const std::string& truth, const std::vector<std::string>& extra = {})
      : process(Args(rig, truth, extra)) {
    process.ReadLine();  // "rig-sim: turntable on ..., camera ..."
  }
  static std::vector<std::string> Args(const std::string& rig, const std::string& truth, const std::vector<std::string>& extra) {
    std::vector<std::string> a = {PHENORIG_BIN_DIR "/rig-sim", "--rig", rig, "--genicam", PHENORIG_SOURCE_DIR "/rigs/sim-camera.xml",
                                  "--camera-serial", "PHENORIG-DAEMON", "--plant", "soybean", "--stage", "V5", "--time-scale",
                                  "2", "--ground-truth", truth};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
};

inline std::string WaitForScan(httplib::Client& c, int64_t id, const std::function<bool(const json&)>& done, int timeout_s) {
  json scan;
  for (int i = 0; i < timeout_s * 10; ++i) {
    if (auto r = c.Get("/api/scans/" + std::to_string(id))) {
      scan = json::parse(r->body);
      if (done(scan)) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return scan.dump();
}

// Processes whose command line names `text` (a job's scan folder, a stand-in's path).
inline std::vector<int> ProcessesMentioning(const std::string& text) {
  std::vector<int> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "cmdline", std::ios::binary);
    std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmdline.find(text) != std::string::npos && std::stoi(name) != getpid()) out.push_back(std::stoi(name));
  }
  return out;
}

// Waits (up to timeout_s) until some process names `text` (want = true) or none does (false);
// true when it came to pass. A process killed with its parent can take a moment to be reaped
// on a busy machine, so a check for "none left" waits rather than looking once.
inline bool WaitForProcessesMentioning(const std::string& text, bool want, double timeout_s) {
  for (int i = 0; i <= timeout_s * 20; ++i) {
    if (ProcessesMentioning(text).empty() != want) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// The (first) job of a scan from GET /api/jobs, or an empty object.
inline json JobOfScan(httplib::Client& c, int64_t scan) {
  auto r = c.Get("/api/jobs");
  for (const auto& j : json::parse(r ? r->body : "[]", nullptr, false))
    if (j.is_object() && j.value("scan", 0LL) == scan) return j;
  return json::object();
}

inline int64_t StartScanOf(httplib::Client& c, const std::string& plant) {
  auto started = c.Post("/api/scans", json{{"plant", plant}}.dump(), "application/json");
  return started && started->status == 202 ? json::parse(started->body)["id"].get<int64_t>() : -1;
}

}  // namespace phenorig::daemon_harness

// A real single-node Slurm cluster (Debian's slurmctld, slurmd and munge) for one test binary:
// started in a short temp folder (socket paths) on its own ports by slurm_cluster.sh, with
// SLURM_CONF set for this process and the processes it starts; stopped, every job ended, at exit.
#pragma once
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "shell.hpp"

namespace phenorig::testing {

struct SlurmTestCluster {
  std::string dir;
  bool up = false;
  std::string error;
  explicit SlurmTestCluster(int port_base) : dir("/tmp/phenorig-slurm-" + std::to_string(getpid())) {
    const auto r = Shell("bash " PHENORIG_SOURCE_DIR "/tests/support/slurm_cluster.sh start " + dir + " " + std::to_string(port_base));
    up = r.status == 0;
    error = r.text;
    if (up) setenv("SLURM_CONF", (dir + "/slurm.conf").c_str(), 1);
  }
  ~SlurmTestCluster() {
    Shell("bash " PHENORIG_SOURCE_DIR "/tests/support/slurm_cluster.sh stop " + dir);
    std::filesystem::remove_all(dir);
  }
  // slurm_cluster.sh's other verbs: kill-slurmd, start-slurmd, restart-slurmctld [DOWN_S].
  Output Do(const std::string& verb, const std::string& arg = "") const {
    return Shell("bash " PHENORIG_SOURCE_DIR "/tests/support/slurm_cluster.sh " + verb + " " + dir + " " + arg);
  }
};

}  // namespace phenorig::testing

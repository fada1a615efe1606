// Runs a program with an argument vector (no shell, so no quoting or injection), its standard
// output and error merged, each line appended to a log file and passed to a callback as it comes.
// The program is killed when the thread that started it ends (PR_SET_PDEATHSIG), so it cannot
// outlive a cancelled job or a killed daemon.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "result.hpp"

namespace phenorig {

struct ProcessResult {
  int exit_code = 0;             // the program's exit status, or 128 + signal
  std::string last_lines;        // its final lines, for an error message
};

// Fails only when the program cannot be started; a non-zero exit is in the result.
Result<ProcessResult> RunProcess(const std::vector<std::string>& argv, const std::string& log_path,
                                 const std::function<void(const std::string& line)>& on_line = {});

// The first executable called `name` on PATH (or `name` itself if it holds a slash), or empty.
std::string FindExecutable(const std::string& name);

}  // namespace phenorig

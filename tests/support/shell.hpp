// Runs a command line the way a user would and captures its exit status and output (stdout and
// stderr together).
#pragma once
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace phenorig::testing {

struct Output {
  int status;
  std::string text;
};

inline Output Shell(const std::string& command) {
  Output r{0, ""};
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.text.append(buf.data(), n);
  r.status = WEXITSTATUS(pclose(p));
  return r;
}

}  // namespace phenorig::testing

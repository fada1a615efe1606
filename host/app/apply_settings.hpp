// `--set name=value` for the trait commands: each setting through options.Set, one message on the
// first bad one.
#pragma once
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace phenorig::app {

// false (after one message naming the command and the setting) on a bad one.
template <class Options>
bool ApplySettings(const char* command, const std::vector<std::string>& settings, Options& options) {
  for (const std::string& s : settings) {
    const auto eq = s.find('=');
    double value = 0;
    try {
      if (eq == std::string::npos) throw std::invalid_argument(s);
      size_t used = 0;
      value = std::stod(s.substr(eq + 1), &used);
      if (used != s.size() - eq - 1) throw std::invalid_argument(s);
    } catch (const std::exception&) {
      std::cerr << "phenorig " << command << ": --set '" << s << "': expected name=number, e.g. voxel_size_m=0.01\n";
      return false;
    }
    if (auto ok = options.Set(s.substr(0, eq), value); !ok) {
      std::cerr << "phenorig " << command << ": --set: " << ok.error().message << "\n";
      return false;
    }
  }
  return true;
}

}  // namespace phenorig::app

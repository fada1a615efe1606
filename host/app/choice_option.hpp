// A command-line option whose value is one of an enum's names (util/choice.hpp): CLI11 checks
// the name, lists the choices in the help, and the enum is set.
#pragma once
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "util/choice.hpp"

namespace phenorig::app {

template <class Enum, size_t N>
CLI::Option* AddChoiceOption(CLI::App* app, const std::string& flag, Enum& target, const std::array<const char*, N>& names,
                             const std::string& help) {
  const std::vector<std::string> allowed(names.begin(), names.end());
  return app
      ->add_option_function<std::string>(
          flag, [&target, names](const std::string& text) { target = *ChoiceOf<Enum>(names, text); },
          help + " (default: " + ChoiceName(names, target) + ")")
      ->check(CLI::IsMember(allowed));
}

}  // namespace phenorig::app

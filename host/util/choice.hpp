// Settings that take one of a fixed set of names, held as enums: `names[i]` is the name of enum
// value i, one table per setting (the rig file, the command line and job specifications all read
// and write the same names).
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace phenorig {

template <class Enum, size_t N>
const char* ChoiceName(const std::array<const char*, N>& names, Enum value) {
  return names[static_cast<size_t>(value)];
}

template <class Enum, size_t N>
std::optional<Enum> ChoiceOf(const std::array<const char*, N>& names, std::string_view text) {
  for (size_t i = 0; i < N; ++i)
    if (text == names[i]) return static_cast<Enum>(i);
  return std::nullopt;
}

// "a", "b" or "c": for messages that list the choices.
template <size_t N>
std::string ChoiceList(const std::array<const char*, N>& names) {
  std::string out;
  for (size_t i = 0; i < N; ++i) out += std::string(i == 0 ? "" : i + 1 == N ? " or " : ", ") + "\"" + names[i] + "\"";
  return out;
}

}  // namespace phenorig

// Text from a file, made safe to quote in a one-line message: control bytes and bytes above
// ASCII appear as \xNN, and a long run is cut with "...". A message a user sees is one printable
// line even when the file it quotes is binary.
#pragma once
#include <string>
#include <string_view>

namespace phenorig {

inline std::string Printable(std::string_view text, size_t max_chars = 60) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (const char ch : text) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const auto b = static_cast<unsigned char>(ch);
    if (b >= 0x20 && b < 0x7f) {
      out += ch;
    } else {
      out += "\\x";
      out += kHex[b >> 4];
      out += kHex[b & 15];
    }
  }
  return out;
}

}  // namespace phenorig

// A bound on TOML text before toml++ parses it. toml++ parses nested arrays, inline tables and
// dotted keys by recursion, so a hostile file (a key 50,000 levels deep) overflows the stack.
// Hosted builds only (the host's configuration loader and the Linux port's board file); the MCU
// image parses no text.
#pragma once
#include <algorithm>
#include <string>
#include <string_view>

namespace phenorig::config {

inline constexpr size_t kMaxTomlBytes = 1 << 20;
inline constexpr int kMaxTomlDepth = 32;

// The first place where brackets nest, or a dotted key runs, deeper than kMaxTomlDepth: "line:col",
// or empty. Strings and comments are skipped as TOML defines them.
inline std::string TooDeep(std::string_view text) {
  int line = 1, col = 0, depth = 0, dots = 0;
  size_t i = 0;
  auto at = [&] { return std::to_string(line) + ":" + std::to_string(col + 1); };
  auto advance = [&] {
    if (text[i] == '\n') ++line, col = 0;
    else ++col;
    ++i;
  };
  while (i < text.size()) {
    const char ch = text[i];
    if (ch == '#') {
      while (i < text.size() && text[i] != '\n') advance();
      continue;
    }
    if (ch == '"' || ch == '\'') {
      const bool triple = text.substr(i, 3) == std::string(3, ch);
      const std::string close = triple ? std::string(3, ch) : std::string(1, ch);
      for (size_t k = 0; k < close.size(); ++k) advance();
      while (i < text.size() && text.substr(i, close.size()) != close) {
        if (!triple && text[i] == '\n') break;  // an unterminated string: toml++ says where
        if (ch == '"' && text[i] == '\\' && i + 1 < text.size()) advance();
        advance();
      }
      for (size_t k = 0; k < close.size() && i < text.size(); ++k) advance();
      continue;
    }
    if (ch == '[' || ch == '{') {
      if (++depth > kMaxTomlDepth) return at();
      dots = 0;
    } else if (ch == ']' || ch == '}') {
      depth = std::max(0, depth - 1);
      dots = 0;
    } else if (ch == '=' || ch == ',' || ch == '\n') {
      dots = 0;
    } else if (ch == '.' && ++dots > kMaxTomlDepth) {
      return at();
    }
    advance();
  }
  return "";
}

}  // namespace phenorig::config

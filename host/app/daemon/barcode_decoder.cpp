#include "barcode_decoder.hpp"

namespace phenorig::daemon {

std::optional<std::string> CodeAssembler::Feed(char c) {
  if (c == '\r' || c == '\n') return End();
  if (c >= 0x20 && c < 0x7f && code_.size() < 128) code_ += c;
  return std::nullopt;
}

std::optional<std::string> CodeAssembler::End() {
  if (code_.empty()) return std::nullopt;  // CR LF, or a bare terminator: nothing to report
  std::string code;
  code.swap(code_);
  return code;
}

namespace {
// The US layout's rows as the kernel numbers them (KEY_1 = 2 .. KEY_EQUAL = 13, KEY_Q = 16 ..).
struct Row {
  unsigned first;
  const char* plain;
  const char* shifted;
};
constexpr Row kRows[] = {
    {KEY_1, "1234567890-=", "!@#$%^&*()_+"},
    {KEY_Q, "qwertyuiop[]", "QWERTYUIOP{}"},
    {KEY_A, "asdfghjkl;'`", "ASDFGHJKL:\"~"},
    {KEY_BACKSLASH, "\\zxcvbnm,./", "|ZXCVBNM<>?"},
};
}  // namespace

char UsKeyChar(unsigned key, bool shift) {
  for (const Row& row : kRows) {
    const std::string_view keys = shift ? row.shifted : row.plain;
    if (key >= row.first && key < row.first + keys.size()) return keys[key - row.first];
  }
  if (key == KEY_SPACE) return ' ';
  // The keypad, which some readers use for digits.
  switch (key) {
    case KEY_KP0: return '0';
    case KEY_KP1: return '1';
    case KEY_KP2: return '2';
    case KEY_KP3: return '3';
    case KEY_KP4: return '4';
    case KEY_KP5: return '5';
    case KEY_KP6: return '6';
    case KEY_KP7: return '7';
    case KEY_KP8: return '8';
    case KEY_KP9: return '9';
    case KEY_KPMINUS: return '-';
    case KEY_KPPLUS: return '+';
    case KEY_KPDOT: return '.';
    case KEY_KPSLASH: return '/';
    case KEY_KPASTERISK: return '*';
    default: return 0;
  }
}

std::optional<std::string> KeyboardDecoder::Feed(const input_event& e) {
  if (e.type != EV_KEY) return std::nullopt;  // EV_SYN, EV_MSC scan codes: not keys
  if (e.code == KEY_LEFTSHIFT || e.code == KEY_RIGHTSHIFT) {
    shift_ = e.value != 0;
    return std::nullopt;
  }
  if (e.value != 1) return std::nullopt;  // releases and autorepeat
  if (e.code == KEY_ENTER || e.code == KEY_KPENTER || e.code == KEY_TAB) return code_.End();
  if (const char c = UsKeyChar(e.code, shift_)) return code_.Feed(c);
  return std::nullopt;
}

void KeyboardDecoder::Reset() {
  shift_ = false;
  code_.Reset();
}

}  // namespace phenorig::daemon

// What a barcode reader sends, turned into codes. Two kinds of reader:
//  - serial (USB-CDC or RS-232): ASCII bytes, each code ended by CR or LF;
//  - keyboard wedge (USB HID, read through Linux evdev, /dev/input/event*): key presses, each code
//    ended by Enter (or Tab, which some readers are set to send). Readers type as a US keyboard
//    does, so the key map is the US layout with Shift.
// Both keep printable ASCII only (noise never becomes a plant id) and at most 128 characters.
#pragma once
#include <linux/input.h>

#include <optional>
#include <string>

namespace phenorig::daemon {

// Collects characters into codes; Feed() returns a code when its terminator arrives.
class CodeAssembler {
 public:
  std::optional<std::string> Feed(char c);
  std::optional<std::string> End();  // the terminator itself
  void Reset() { code_.clear(); }

 private:
  std::string code_;
};

// One evdev event of a keyboard-wedge reader; a code when Enter or Tab is pressed.
class KeyboardDecoder {
 public:
  std::optional<std::string> Feed(const input_event& e);
  void Reset();

 private:
  bool shift_ = false;
  CodeAssembler code_;
};

// The character a key gives on a US layout (0 for keys that give none, such as Shift).
char UsKeyChar(unsigned key, bool shift);

}  // namespace phenorig::daemon

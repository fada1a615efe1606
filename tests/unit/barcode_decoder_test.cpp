// Barcode readers' input into codes (host/app/daemon/barcode_decoder.hpp): a serial reader's bytes
// and a keyboard wedge's evdev key events, as the kernel delivers them (press, release, SYN).
#include "daemon/barcode_decoder.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace phenorig::daemon {
namespace {

input_event Key(unsigned code, int value) {
  input_event e{};
  e.type = EV_KEY;
  e.code = static_cast<__u16>(code);
  e.value = value;
  return e;
}

// What the kernel reports for one key stroke: MSC_SCAN, press, SYN, release, SYN.
void Stroke(std::vector<input_event>& out, unsigned code) {
  input_event scan{};
  scan.type = EV_MSC;
  scan.code = MSC_SCAN;
  scan.value = 0x70004;
  input_event syn{};
  syn.type = EV_SYN;
  out.insert(out.end(), {scan, Key(code, 1), syn, Key(code, 0), syn});
}

std::vector<std::string> Decode(const std::vector<input_event>& events) {
  KeyboardDecoder d;
  std::vector<std::string> codes;
  for (const auto& e : events)
    if (auto c = d.Feed(e)) codes.push_back(*c);
  return codes;
}

TEST(BarcodeDecoder, SerialCodesEndAtCrOrLfAndKeepPrintableAsciiOnly) {
  CodeAssembler a;
  std::vector<std::string> codes;
  for (char c : std::string("4006381333931\r\nSOY-\x01" "12\n\r\n"))
    if (auto code = a.Feed(c)) codes.push_back(*code);
  EXPECT_EQ(codes, (std::vector<std::string>{"4006381333931", "SOY-12"})) << "CR LF is one end; a control byte is noise";
}

TEST(BarcodeDecoder, AKeyboardWedgeTypesDigitsAndEnter) {
  std::vector<input_event> events;
  for (unsigned k : {KEY_4, KEY_0, KEY_0, KEY_6, KEY_KP3, KEY_8, KEY_1}) Stroke(events, k);
  Stroke(events, KEY_ENTER);
  EXPECT_EQ(Decode(events), std::vector<std::string>{"4006381"}) << "keypad digits count as digits";
}

TEST(BarcodeDecoder, ShiftGivesCapitalsAndSymbolsAsOnAUsKeyboard) {
  std::vector<input_event> events;
  events.push_back(Key(KEY_LEFTSHIFT, 1));
  for (unsigned k : {KEY_S, KEY_O, KEY_Y}) Stroke(events, k);
  events.push_back(Key(KEY_LEFTSHIFT, 0));
  Stroke(events, KEY_MINUS);
  for (unsigned k : {KEY_W, KEY_8, KEY_2, KEY_SLASH, KEY_DOT}) Stroke(events, k);
  events.push_back(Key(KEY_RIGHTSHIFT, 1));
  Stroke(events, KEY_2);
  events.push_back(Key(KEY_RIGHTSHIFT, 0));
  Stroke(events, KEY_TAB);  // some readers end codes with Tab
  EXPECT_EQ(Decode(events), std::vector<std::string>{"SOY-w82/.@"});
}

TEST(BarcodeDecoder, AutorepeatAndKeysWithoutCharactersAreIgnored) {
  std::vector<input_event> events;
  Stroke(events, KEY_ENTER);  // a stray Enter: no empty code
  events.push_back(Key(KEY_7, 1));
  events.push_back(Key(KEY_7, 2));  // autorepeat while held: not a second 7
  events.push_back(Key(KEY_7, 0));
  Stroke(events, KEY_LEFTCTRL);
  Stroke(events, KEY_F5);
  Stroke(events, KEY_KPENTER);
  EXPECT_EQ(Decode(events), std::vector<std::string>{"7"});
}

TEST(BarcodeDecoder, EveryUsRowMapsToItsCharacters) {
  EXPECT_EQ(UsKeyChar(KEY_Q, false), 'q');
  EXPECT_EQ(UsKeyChar(KEY_P, true), 'P');
  EXPECT_EQ(UsKeyChar(KEY_L, false), 'l');
  EXPECT_EQ(UsKeyChar(KEY_APOSTROPHE, true), '"');
  EXPECT_EQ(UsKeyChar(KEY_Z, false), 'z');
  EXPECT_EQ(UsKeyChar(KEY_M, true), 'M');
  EXPECT_EQ(UsKeyChar(KEY_0, false), '0');
  EXPECT_EQ(UsKeyChar(KEY_EQUAL, true), '+');
  EXPECT_EQ(UsKeyChar(KEY_BACKSLASH, false), '\\');
  EXPECT_EQ(UsKeyChar(KEY_SPACE, false), ' ');
  EXPECT_EQ(UsKeyChar(KEY_LEFTSHIFT, false), 0);
}

}  // namespace
}  // namespace phenorig::daemon

// libFuzzer target over the firmware's request handling: ModbusSlave (PDU parsing, address and
// value checks, the register bank, the controller's commands) and the RTU framer, on fakes.
//
// Input: a sequence of [length][request PDU of that length][ticks to run]. Any crash, hang or
// sanitizer report fails; so does a response that breaks the protocol's shape.
#include <stddef.h>
#include <stdint.h>

#include "core/rtu_framer.hpp"
#include "fake_board.hpp"

namespace {

void Require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace phenorig::fw;
  testing::Bench bench;
  RtuFramer framer(bench.slave, 1, 19200);
  size_t i = 0;
  uint64_t t = 0;
  while (i < size) {
    const size_t length = data[i++];
    if (i + length > size) break;
    const uint8_t* pdu = data + i;
    i += length;
    uint8_t response[ModbusSlave::kMaxPdu];
    const size_t n = bench.slave.Handle(pdu, length, response, sizeof response);
    Require(n <= ModbusSlave::kMaxPdu);
    if (length > 0) {
      Require(n >= 2);
      if (response[0] & 0x80) {
        Require(n == 2 && response[0] == (pdu[0] | 0x80));
        Require(response[1] == 1 || response[1] == 2 || response[1] == 3 || response[1] == 6);
      } else {
        Require(response[0] == pdu[0]);
      }
    }
    // The same bytes as an RTU frame body, to exercise the framer's CRC and address paths.
    for (size_t k = 0; k < length; ++k) framer.OnByte(pdu[k], t += 500);
    uint8_t adu[RtuFramer::kMaxAdu];
    Require(framer.Poll(t += 5000, adu, sizeof adu) <= RtuFramer::kMaxAdu);
    const unsigned ticks = i < size ? data[i++] : 0;
    for (unsigned k = 0; k < ticks * 10u; ++k) bench.Tick();
    Require(bench.controller.state() <= phenorig::State::kFault);
  }
  return 0;
}

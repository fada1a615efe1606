// RTU framing for the MCU port: CRC, address filtering, the inter-frame gap.
#include <gtest/gtest.h>

#include "core/rtu_framer.hpp"
#include "fake_board.hpp"

namespace phenorig::fw {
namespace {

using Bytes = std::vector<uint8_t>;

TEST(Crc16Modbus, MatchesTheSpecificationExample) {
  // "01 03 00 00 00 0A" is sent with CRC bytes C5 CD (Modbus over serial line V1.02, and every tool).
  const uint8_t frame[] = {0x01, 0x03, 0x00, 0x00, 0x00, 0x0A};
  EXPECT_EQ(Crc16Modbus(frame, sizeof frame), 0xCDC5);
}

struct Wire {
  testing::Bench bench;
  RtuFramer framer{bench.slave, 1, 19200};
  uint64_t t = 0;
  Bytes Send(Bytes adu, bool add_crc = true) {
    if (add_crc) {
      const uint16_t crc = Crc16Modbus(adu.data(), adu.size());
      adu.push_back(static_cast<uint8_t>(crc));
      adu.push_back(static_cast<uint8_t>(crc >> 8));
    }
    for (uint8_t byte : adu) framer.OnByte(byte, t += 573);  // one character at 19200 baud
    uint8_t out[RtuFramer::kMaxAdu];
    EXPECT_EQ(framer.Poll(t + 100, out, sizeof out), 0u) << "no answer before 3.5 characters of silence";
    const size_t n = framer.Poll(t += 2100, out, sizeof out);
    return {out, out + n};
  }
};

TEST(RtuFramer, AnswersWithAddressAndCrc) {
  Wire w;
  const Bytes reply = w.Send({1, 4, 0, 0, 0, 1});
  ASSERT_EQ(reply.size(), 7u);
  EXPECT_EQ(Bytes(reply.begin(), reply.begin() + 5), (Bytes{1, 4, 2, 0x50, 0x52}));
  EXPECT_EQ(Crc16Modbus(reply.data(), 5), reply[5] | (reply[6] << 8));
}

TEST(RtuFramer, DropsBadCrcAndOtherUnits) {
  Wire w;
  EXPECT_TRUE(w.Send({1, 4, 0, 0, 0, 1, 0x12, 0x34}, false).empty());
  EXPECT_EQ(w.framer.frames_dropped(), 1u);
  EXPECT_TRUE(w.Send({7, 4, 0, 0, 0, 1}).empty());
}

TEST(RtuFramer, BroadcastWritesActButAreNotAnswered) {
  Wire w;
  EXPECT_TRUE(w.Send({0, 6, 0, 1, 0x07, 0xD0}).empty());
  EXPECT_EQ(w.bench.bank.Get(reg::Space::HR, reg::HR_SPEED_MRPM), 2000);
}

TEST(RtuFramer, ExceptionsTravelFramed) {
  Wire w;
  const Bytes reply = w.Send({1, 3, 1, 0, 0, 1});
  ASSERT_EQ(reply.size(), 5u);
  EXPECT_EQ(reply[1], 0x83);
  EXPECT_EQ(reply[2], 0x02);
}

}  // namespace
}  // namespace phenorig::fw

// The bytes of the server's answers at the PDU level: normal responses and each exception.
#include <gtest/gtest.h>

#include "fake_board.hpp"

namespace phenorig::fw {
namespace {

using testing::Bench;
using Bytes = std::vector<uint8_t>;

TEST(ModbusSlave, ReadsTheIdentificationRegisters) {
  Bench b;
  EXPECT_EQ(b.Request({4, 0, 0, 0, 4}), (Bytes{4, 8, 0x50, 0x52, 0, reg::kMapVersion, 0, kFirmwareMajor, 0, kFirmwareMinor}));
}

TEST(ModbusSlave, ReadsHoldingRegistersWithTheirDefaults) {
  Bench b;
  // SPEED_MRPM 1200 = 0x04B0, ACCEL_MRPM_S 2400 = 0x0960.
  EXPECT_EQ(b.Request({3, 0, 1, 0, 2}), (Bytes{3, 4, 0x04, 0xB0, 0x09, 0x60}));
}

TEST(ModbusSlave, IllegalAddressIsException2) {
  Bench b;
  EXPECT_EQ(b.Request({3, 0x01, 0x00, 0, 1}), (Bytes{0x83, 0x02})) << "beyond the holding registers";
  EXPECT_EQ(b.Request({4, 0, 30, 0, 1}), (Bytes{0x84, 0x02})) << "a hole in the input registers";
  EXPECT_EQ(b.Request({4, 0, 20, 0, 10}), (Bytes{0x84, 0x02})) << "a range running into a hole";
  EXPECT_EQ(b.Request({1, 0, 5, 0, 1}), (Bytes{0x81, 0x02})) << "no such coil";
  EXPECT_EQ(b.Request({5, 0, 9, 0xFF, 0}), (Bytes{0x85, 0x02}));
}

TEST(ModbusSlave, IllegalValueIsException3) {
  Bench b;
  EXPECT_EQ(b.WriteRegister(reg::HR_SPEED_MRPM, 5000), (Bytes{0x86, 0x03})) << "above 3.0 rpm";
  EXPECT_EQ(b.WriteRegister(reg::HR_SPEED_MRPM, 50), (Bytes{0x86, 0x03})) << "below 0.1 rpm";
  EXPECT_EQ(b.WriteRegister(reg::HR_COMMAND, 99), (Bytes{0x86, 0x03})) << "no such command";
  EXPECT_EQ(b.Request({5, 0, 0, 0x12, 0x34}), (Bytes{0x85, 0x03})) << "a coil takes 0xFF00 or 0x0000 only";
  EXPECT_EQ(b.Request({3, 0, 0, 0, 0}), (Bytes{0x83, 0x03})) << "quantity 0";
  EXPECT_EQ(b.Request({3, 0, 0, 0, 126}), (Bytes{0x83, 0x03})) << "quantity over 125";
  // TARGET_CDEG is 32 bits: 0x7FFFFFFF is beyond +-1000 turns even though each half is a fine word.
  EXPECT_EQ(b.Request({16, 0, 3, 0, 2, 4, 0x7F, 0xFF, 0xFF, 0xFF}), (Bytes{0x90, 0x03}));
  EXPECT_EQ(b.Request({3, 0, 1, 0, 1}), (Bytes{3, 2, 0x04, 0xB0})) << "nothing was written";
}

TEST(ModbusSlave, MalformedFramesAreException3AndChangeNothing) {
  Bench b;
  EXPECT_EQ(b.Request({3, 0, 0, 0}), (Bytes{0x83, 0x03})) << "one byte short";
  EXPECT_EQ(b.Request({3, 0, 0, 0, 1, 9}), (Bytes{0x83, 0x03})) << "one byte long";
  EXPECT_EQ(b.Request({16, 0, 1, 0, 1, 4, 0x05, 0xDC}), (Bytes{0x90, 0x03})) << "byte count says 4, carries 2";
  EXPECT_EQ(b.Request({16, 0, 1, 0, 2, 4, 0x05, 0xDC}), (Bytes{0x90, 0x03})) << "count says 2 registers, carries 1";
  EXPECT_EQ(b.Request({15, 0, 0, 0, 2, 2, 0x03}), (Bytes{0x8F, 0x03})) << "2 coils fit in 1 byte";
  EXPECT_EQ(b.Request({23, 0, 1, 0, 1, 0, 1, 0, 1, 2, 0x05}), (Bytes{0x97, 0x03}));
  EXPECT_EQ(b.Request({3, 0, 1, 0, 1}), (Bytes{3, 2, 0x04, 0xB0}));
}

TEST(ModbusSlave, UnsupportedFunctionIsException1) {
  Bench b;
  EXPECT_EQ(b.Request({0x2B, 0x0E, 1, 0}), (Bytes{0xAB, 0x01}));
  EXPECT_EQ(b.Request({8, 0, 0, 0x12, 0x34}), (Bytes{0x88, 0x01}));
}

TEST(ModbusSlave, HolesInTheMapCannotBeWritten) {
  Bench b;
  EXPECT_EQ(b.Request({6, 0, 0, 0, 0}).size(), 5u) << "HR 0 is writable";
  EXPECT_EQ(b.Request({16, 0, 18, 0, 3, 6, 0, 0, 0, 0, 0, 0}), (Bytes{0x90, 0x02})) << "HR 19 is a hole";
}

TEST(ModbusSlave, WritesEchoAndTakeEffect) {
  Bench b;
  EXPECT_EQ(b.WriteRegister(reg::HR_SPEED_MRPM, 1500), (Bytes{6, 0, 1, 0x05, 0xDC}));
  EXPECT_EQ(b.Request({16, 0, 5, 0, 2, 4, 0, 3, 0, 1}), (Bytes{16, 0, 5, 0, 2}));
  EXPECT_EQ(b.bank.Get(reg::Space::HR, reg::HR_TURNS), 3);
  EXPECT_EQ(b.bank.Get(reg::Space::HR, reg::HR_DIRECTION), 1);
  EXPECT_EQ(b.Request({15, 0, 0, 0, 2, 1, 0x00}), (Bytes{15, 0, 0, 0, 2}));
  EXPECT_EQ(b.Request({1, 0, 0, 0, 2}), (Bytes{1, 1, 0x00}));
  EXPECT_EQ(b.Request({5, 0, 0, 0xFF, 0x00}), (Bytes{5, 0, 0, 0xFF, 0x00}));
  EXPECT_EQ(b.Request({1, 0, 0, 0, 2}), (Bytes{1, 1, 0x01}));
}

TEST(ModbusSlave, ReadWriteMultipleWritesBeforeItReads) {
  Bench b;
  // Write SPEED 2000 (0x07D0) and read SPEED..ACCEL back in one FC 23.
  EXPECT_EQ(b.Request({23, 0, 1, 0, 2, 0, 1, 0, 1, 2, 0x07, 0xD0}), (Bytes{23, 4, 0x07, 0xD0, 0x09, 0x60}));
}

TEST(ModbusSlave, DiscreteInputsMirrorTheState) {
  Bench b;
  b.estop.level = true;
  b.Tick();
  // DI 3 e-stop and DI 4 fault; the drive is off.
  EXPECT_EQ(b.Request({2, 0, 0, 0, 7}), (Bytes{2, 1, 0x18}));
}

TEST(ModbusSlave, CommandAndSetpointsInOneRequestUseTheNewSetpoints) {
  Bench b;
  // HR 0..1: command 4 (rotate) and speed 3000 in one FC 16.
  EXPECT_EQ(b.Request({16, 0, 0, 0, 2, 4, 0, 4, 0x0B, 0xB8}), (Bytes{16, 0, 0, 0, 2}));
  b.Run(3.0);
  EXPECT_EQ(b.controller.motion().SpeedMrpm(), 3000);
}

}  // namespace
}  // namespace phenorig::fw

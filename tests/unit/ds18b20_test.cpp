// The MCU's DS18B20 reader against a simulated sensor at the level of the bus's time slots: the
// device decodes the bits written to it (ROM and function commands, least significant bit
// first), converts only when told and only within 750 ms, and answers a scratchpad read bit by
// bit with Maxim's CRC. Faults are the wire's: no presence pulse, a flipped bit, a line held low.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core/ds18b20.hpp"

namespace phenorig::fw {
namespace {

class SimulatedDs18b20 : public hal::OneWireBus {
 public:
  explicit SimulatedDs18b20(const uint64_t& now_us) : now_us_(now_us) {}

  // What the wire does.
  bool present = true;
  bool stuck_low = false;
  int flip_bits_in_reads = 0;  // this many scratchpad reads have one bit flipped
  int16_t air_raw = 369;       // 1/16 C: 23.0625 C

  // What the test looks at.
  int slots = 0;  // every call is one slot (a reset's two halves count as one each)
  int conversions = 0;

  void BeginReset() override {
    ++slots;
    bits_in_ = 0;
    byte_in_ = 0;
    commands_.clear();
    reading_ = false;
  }
  bool EndReset() override {
    ++slots;
    return stuck_low || present;  // a line held low looks like a presence pulse
  }
  void WriteBit(bool bit) override {
    ++slots;
    if (!present || stuck_low) return;
    byte_in_ = static_cast<uint8_t>(byte_in_ | (bit ? 1u << bits_in_ : 0u));
    if (++bits_in_ < 8) return;
    commands_.push_back(byte_in_);
    bits_in_ = 0;
    byte_in_ = 0;
    if (commands_.size() == 2 && commands_[0] == 0xCC) Command(commands_[1]);
  }
  bool ReadBit() override {
    ++slots;
    if (stuck_low) return false;
    if (!present || !reading_) return true;  // nobody pulls the line: it reads high
    const bool bit = ((scratchpad_[read_bit_ / 8] >> (read_bit_ % 8)) & 1) != 0;
    const bool flip = flipping_ && read_bit_ == 3;
    ++read_bit_;
    return bit != flip;
  }

 private:
  void Command(uint8_t c) {
    if (c == 0x44) {
      ++conversions;
      converted_at_us_ = now_us_;
      pending_raw_ = air_raw;
    } else if (c == 0xBE) {
      // A conversion is done 750 ms after it began; read earlier, the register holds what it held.
      if (converted_at_us_ != kNever && now_us_ >= converted_at_us_ + 750'000) temperature_raw_ = pending_raw_;
      const uint16_t t = static_cast<uint16_t>(temperature_raw_);
      const uint8_t bytes[8] = {static_cast<uint8_t>(t & 0xFF), static_cast<uint8_t>(t >> 8), 0x4B, 0x46, 0x7F, 0xFF, 0x0C, 0x10};
      for (int i = 0; i < 8; ++i) scratchpad_[i] = bytes[i];
      scratchpad_[8] = OneWireCrc8(scratchpad_, 8);
      reading_ = true;
      read_bit_ = 0;
      flipping_ = flip_bits_in_reads > 0;
      if (flipping_) --flip_bits_in_reads;
    }
  }
  static constexpr uint64_t kNever = ~uint64_t{0};
  const uint64_t& now_us_;
  int bits_in_ = 0;
  uint8_t byte_in_ = 0;
  std::vector<uint8_t> commands_;
  bool reading_ = false, flipping_ = false;
  int read_bit_ = 0;
  uint8_t scratchpad_[9] = {};
  uint64_t converted_at_us_ = kNever;
  int16_t pending_raw_ = 0, temperature_raw_ = 0x0550;  // 85.00 C from power-on
};

// The MCU's loop: one Poll per 1 ms tick, for `seconds`.
struct Loop {
  uint64_t now_us = 0;
  SimulatedDs18b20 sensor{now_us};
  Ds18b20Reader reader{sensor, 2'000'000};
  int most_slots_in_a_tick = 0;
  void Run(double seconds) {
    for (const uint64_t end = now_us + static_cast<uint64_t>(seconds * 1e6); now_us < end; now_us += 1000) {
      const int before = sensor.slots;
      reader.Poll(now_us);
      most_slots_in_a_tick = std::max(most_slots_in_a_tick, sensor.slots - before);
    }
  }
};

TEST(OneWireCrc, MatchesMaximsWorkedExample) {
  // Maxim's application note 27: the ROM code 02 1C B8 01 00 00 00 has the CRC A2.
  const uint8_t rom[7] = {0x02, 0x1C, 0xB8, 0x01, 0x00, 0x00, 0x00};
  EXPECT_EQ(OneWireCrc8(rom, 7), 0xA2);
}

TEST(Ds18b20Reader, ReadsTheAirAfterAConversionOneSlotPerTick) {
  Loop loop;
  EXPECT_EQ(loop.reader.Read().temperature, hal::SensorStatus::kAbsent) << "nothing read yet";
  loop.Run(1.0);  // a cycle: ~17 slots, 750 ms, ~90 slots
  ASSERT_EQ(loop.reader.Read().temperature, hal::SensorStatus::kOk);
  EXPECT_EQ(loop.reader.Read().temperature_cdeg, 2306) << "23.0625 C to the nearest 0.01 C";
  EXPECT_EQ(loop.reader.Read().humidity, hal::SensorStatus::kAbsent) << "a DS18B20 has no humidity";
  EXPECT_EQ(loop.most_slots_in_a_tick, 1) << "the control loop is never held for more than one slot";
  EXPECT_EQ(loop.sensor.conversions, 1);
  // The next cycle starts one period (2 s) after the first, with the air's new value.
  loop.sensor.air_raw = -162;  // -10.125 C
  loop.Run(1.5);
  EXPECT_EQ(loop.reader.Read().temperature_cdeg, 2306) << "not yet read again";
  EXPECT_EQ(loop.sensor.conversions, 2);
  loop.Run(0.6);
  EXPECT_EQ(loop.reader.Read().temperature_cdeg, -1013) << "-10.125 C, rounded away from zero";
}

TEST(Ds18b20Reader, ABadReadKeepsTheLastValueAndThreeInARowAreAFault) {
  Loop loop;
  loop.Run(1.0);
  ASSERT_EQ(loop.reader.Read().temperature, hal::SensorStatus::kOk);
  loop.sensor.air_raw = 400;
  loop.sensor.flip_bits_in_reads = 1;
  loop.Run(2.0);
  EXPECT_EQ(loop.reader.Read().temperature, hal::SensorStatus::kOk) << "one bad CRC is noise";
  EXPECT_EQ(loop.reader.Read().temperature_cdeg, 2306) << "the last good value stands";
  loop.sensor.flip_bits_in_reads = 3;
  loop.Run(6.0);
  EXPECT_EQ(loop.reader.Read().temperature, hal::SensorStatus::kFault);
  loop.Run(2.0);
  ASSERT_EQ(loop.reader.Read().temperature, hal::SensorStatus::kOk) << "a good read clears it";
  EXPECT_EQ(loop.reader.Read().temperature_cdeg, 2500);
}

TEST(Ds18b20Reader, NoPresenceIsAbsentAndALineHeldLowIsAFaultNeverZeroDegrees) {
  Loop loop;
  loop.sensor.present = false;
  loop.Run(3.0);
  EXPECT_EQ(loop.reader.Read().temperature, hal::SensorStatus::kAbsent);
  loop.sensor.present = true;  // plugged in
  loop.Run(2.0);
  ASSERT_EQ(loop.reader.Read().temperature, hal::SensorStatus::kOk);
  loop.sensor.stuck_low = true;  // a shorted cable: all zeros, whose CRC is zero too
  loop.Run(8.0);
  EXPECT_EQ(loop.reader.Read().temperature, hal::SensorStatus::kFault);
}

// 85.00 C is the register's power-on value: what a sensor that lost its supply mid-cycle, or
// was read before it converted, gives. It is never taken for the air.
TEST(Ds18b20Reader, ThePowerOnValueIsNeverATemperature) {
  uint64_t now = 0;
  SimulatedDs18b20 sensor(now);
  sensor.air_raw = 0x0550;  // the sensor converts to 85.00 C: the same bits as power-on
  Ds18b20Reader reader(sensor, 2'000'000);
  for (; now < 8'000'000; now += 1000) reader.Poll(now);
  EXPECT_EQ(reader.Read().temperature, hal::SensorStatus::kFault);
}

}  // namespace
}  // namespace phenorig::fw

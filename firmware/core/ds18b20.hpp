// A DS18B20 air sensor read over a bare 1-Wire bus (the MCU port; the Linux port has the kernel's
// w1 driver instead), as a ClimateSensor the controller reads like any other.
//
// The conversion takes up to 750 ms and each bit its own 60-120 us slot, so the reader never
// blocks: Poll(), called once per control tick, does at most one slot and then returns. A whole
// cycle (reset, Skip ROM, Convert T; 750 ms; reset, Skip ROM, Read Scratchpad, 9 bytes) costs
// about 110 ticks of one slot each and starts every `period_us`. The scratchpad's CRC (Maxim's
// 8-bit, x^8 + x^5 + x^4 + 1) is checked; one bad read keeps the last good value, three in a
// row report a fault; no presence pulse reports the sensor absent. The power-on value 85.00 C,
// read when no conversion has happened, is never taken for a temperature.
#pragma once
#include <stdint.h>

#include "hal/hal.hpp"

namespace phenorig::fw {

// Maxim/Dallas 1-Wire CRC-8 (reflected polynomial 0x8C) of n bytes.
uint8_t OneWireCrc8(const uint8_t* bytes, int n);

class Ds18b20Reader : public hal::ClimateSensor {
 public:
  static constexpr uint64_t kConversionUs = 750'000;
  static constexpr uint64_t kResetLowUs = 480;
  static constexpr int kFailuresForFault = 3;

  explicit Ds18b20Reader(hal::OneWireBus& bus, uint64_t period_us = 5'000'000) : bus_(bus), period_us_(period_us) {}

  // One step of the cycle, at most one bus slot.
  void Poll(uint64_t now_us);
  hal::ClimateReading Read() override { return reading_; }

 private:
  enum class Step : uint8_t { kIdle, kResetLow, kWrite, kWaitConversion, kRead };
  void StartReset(uint64_t now_us, bool before_read);
  void Failed(hal::SensorStatus why);
  void Decode();

  hal::OneWireBus& bus_;
  uint64_t period_us_;
  Step step_ = Step::kIdle;
  bool reading_phase_ = false;  // false: the convert half of the cycle; true: the read half
  uint64_t due_us_ = 0;         // when the current step may go on
  uint64_t cycle_start_us_ = 0;
  uint8_t command_[2] = {0, 0};
  int bit_ = 0;                 // the next bit of command_ or of scratch_
  uint8_t scratch_[9] = {};
  int failures_ = 0;
  hal::ClimateReading reading_;
};

}  // namespace phenorig::fw

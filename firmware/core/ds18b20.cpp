#include "ds18b20.hpp"

namespace phenorig::fw {

namespace {
constexpr uint8_t kSkipRom = 0xCC, kConvertT = 0x44, kReadScratchpad = 0xBE;
// The temperature register's value after power-on, before any conversion: 85.00 C.
constexpr int16_t kPowerOnRaw = 0x0550;
}  // namespace

uint8_t OneWireCrc8(const uint8_t* bytes, int n) {
  uint8_t crc = 0;
  for (int i = 0; i < n; ++i) {
    uint8_t b = bytes[i];
    for (int k = 0; k < 8; ++k) {
      const bool mix = ((crc ^ b) & 1) != 0;
      crc >>= 1;
      if (mix) crc ^= 0x8C;
      b >>= 1;
    }
  }
  return crc;
}

void Ds18b20Reader::StartReset(uint64_t now_us, bool before_read) {
  bus_.BeginReset();
  reading_phase_ = before_read;
  step_ = Step::kResetLow;
  due_us_ = now_us + kResetLowUs;
}

void Ds18b20Reader::Poll(uint64_t now_us) {
  switch (step_) {
    case Step::kIdle:
      if (now_us < due_us_) return;
      cycle_start_us_ = now_us;
      StartReset(now_us, false);
      return;
    case Step::kResetLow:
      if (now_us < due_us_) return;
      if (!bus_.EndReset()) return Failed(hal::SensorStatus::kAbsent);
      command_[0] = kSkipRom;  // one sensor on the bus: no ROM search
      command_[1] = reading_phase_ ? kReadScratchpad : kConvertT;
      bit_ = 0;
      step_ = Step::kWrite;
      return;
    case Step::kWrite:
      // Least significant bit first, as 1-Wire sends every byte.
      bus_.WriteBit(((command_[bit_ / 8] >> (bit_ % 8)) & 1) != 0);
      if (++bit_ < 16) return;
      bit_ = 0;
      if (reading_phase_) {
        for (uint8_t& b : scratch_) b = 0;
        step_ = Step::kRead;
      } else {
        // The sensor must have its own supply (VDD): on parasite power the line would have to be
        // held high through the conversion, which this open-drain bus does not do.
        step_ = Step::kWaitConversion;
        due_us_ = now_us + kConversionUs;
      }
      return;
    case Step::kWaitConversion:
      if (now_us >= due_us_) StartReset(now_us, true);
      return;
    case Step::kRead:
      if (bus_.ReadBit()) scratch_[bit_ / 8] = static_cast<uint8_t>(scratch_[bit_ / 8] | (1u << (bit_ % 8)));
      if (++bit_ < 72) return;
      Decode();
      return;
  }
}

void Ds18b20Reader::Failed(hal::SensorStatus why) {
  if (why == hal::SensorStatus::kAbsent) {
    failures_ = 0;
    reading_.temperature = why;  // nothing on the bus: unplugged, or never fitted
  } else if (++failures_ >= kFailuresForFault) {
    reading_.temperature = why;  // one bad read is noise on the wire; three are a fault
  }
  step_ = Step::kIdle;
  due_us_ = cycle_start_us_ + period_us_;
}

void Ds18b20Reader::Decode() {
  // Bits 0-4 of the configuration byte always read 1: a line held low reads all zeros, whose
  // CRC is zero too, and must not pass for 0 C.
  const bool valid = OneWireCrc8(scratch_, 8) == scratch_[8] && (scratch_[4] & 0x1F) == 0x1F;
  const int16_t raw = static_cast<int16_t>(static_cast<uint16_t>(scratch_[1]) << 8 | scratch_[0]);
  if (!valid || raw == kPowerOnRaw) return Failed(hal::SensorStatus::kFault);
  // 1/16 C to 0.01 C, rounded to nearest.
  const int32_t hundredths_x4 = static_cast<int32_t>(raw) * 25;
  reading_.temperature = hal::SensorStatus::kOk;
  reading_.temperature_cdeg = static_cast<int16_t>((hundredths_x4 >= 0 ? hundredths_x4 + 2 : hundredths_x4 - 2) / 4);
  failures_ = 0;
  step_ = Step::kIdle;
  due_us_ = cycle_start_us_ + period_us_;
}

}  // namespace phenorig::fw

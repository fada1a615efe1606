#include "rtu_framer.hpp"

namespace phenorig::fw {

uint16_t Crc16Modbus(const uint8_t* data, size_t length) {
  uint16_t crc = 0xFFFF;
  for (size_t i = 0; i < length; ++i) {
    crc ^= data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1) ? static_cast<uint16_t>((crc >> 1) ^ 0xA001) : static_cast<uint16_t>(crc >> 1);
  }
  return crc;
}

RtuFramer::RtuFramer(ModbusSlave& slave, uint8_t unit_id, uint32_t baud) : slave_(slave), unit_id_(unit_id) {
  // 3.5 characters of 11 bits; the specification fixes 1.75 ms above 19200 baud.
  gap_us_ = baud > 19200 ? 1750 : static_cast<uint32_t>(3.5 * 11 * 1'000'000 / baud) + 1;
}

void RtuFramer::OnByte(uint8_t byte, uint64_t now_us) {
  if (length_ < kMaxAdu) frame_[length_++] = byte;
  else overflow_ = true;
  last_byte_us_ = now_us;
}

size_t RtuFramer::Poll(uint64_t now_us, uint8_t* out, size_t capacity) {
  if (length_ == 0 || now_us - last_byte_us_ < gap_us_) return 0;
  const size_t length = length_;
  const bool overflow = overflow_;
  length_ = 0;
  overflow_ = false;
  if (overflow || length < 4 || capacity < kMaxAdu) {
    ++dropped_;
    return 0;
  }
  const uint16_t crc = static_cast<uint16_t>(frame_[length - 2] | (frame_[length - 1] << 8));
  if (Crc16Modbus(frame_, length - 2) != crc) {
    ++dropped_;
    return 0;
  }
  const uint8_t address = frame_[0];
  if (address != unit_id_ && address != 0) return 0;
  const size_t n = slave_.Handle(frame_ + 1, length - 3, out + 1, capacity - 3);
  if (address == 0 || n == 0) return 0;  // broadcasts are served but never answered
  out[0] = unit_id_;
  const uint16_t out_crc = Crc16Modbus(out, n + 1);
  out[n + 1] = static_cast<uint8_t>(out_crc);
  out[n + 2] = static_cast<uint8_t>(out_crc >> 8);
  return n + 3;
}

}  // namespace phenorig::fw

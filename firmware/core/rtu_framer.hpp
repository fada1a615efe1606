// Modbus RTU framing for ports without libmodbus (the MCU): collects bytes, ends a frame after
// 3.5 character times of silence, checks address and CRC, and wraps ModbusSlave's answer.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "modbus_slave.hpp"

namespace phenorig::fw {

// CRC-16/MODBUS (polynomial 0xA001 reflected, initial 0xFFFF), sent low byte first.
uint16_t Crc16Modbus(const uint8_t* data, size_t length);

class RtuFramer {
 public:
  static constexpr size_t kMaxAdu = 256;

  RtuFramer(ModbusSlave& slave, uint8_t unit_id, uint32_t baud);

  void OnByte(uint8_t byte, uint64_t now_us);
  // After the inter-frame gap: serves the frame and writes the response ADU into out. Returns its
  // length; 0 for no frame yet, a bad CRC, another unit's frame or a broadcast.
  size_t Poll(uint64_t now_us, uint8_t* out, size_t capacity);
  uint32_t frames_dropped() const { return dropped_; }

 private:
  ModbusSlave& slave_;
  uint8_t unit_id_;
  uint32_t gap_us_;
  uint8_t frame_[kMaxAdu];
  size_t length_ = 0;
  bool overflow_ = false;
  uint64_t last_byte_us_ = 0;
  uint32_t dropped_ = 0;
};

}  // namespace phenorig::fw

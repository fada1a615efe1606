// Storage for every register of the map, laid out the way libmodbus's modbus_mapping_t expects
// (one uint16_t per register, one uint8_t per bit), so the Linux and sim ports can hand these
// arrays straight to libmodbus and the MCU port can serve them with the core's own PDU handler.
#pragma once
#include <stdint.h>

#include "registers.hpp"

namespace phenorig::fw {

class RegisterBank {
 public:
  static constexpr uint16_t kInputRegisters = reg::SpaceSize(reg::Space::IR);
  static constexpr uint16_t kHoldingRegisters = reg::SpaceSize(reg::Space::HR);
  static constexpr uint16_t kCoils = reg::SpaceSize(reg::Space::CO);
  static constexpr uint16_t kDiscreteInputs = reg::SpaceSize(reg::Space::DI);

  RegisterBank() { LoadDefaults(); }
  void LoadDefaults();

  // Words of IR or HR; bits of CO or DI. Size() counts addresses in the space.
  uint16_t* Words(reg::Space space);
  uint8_t* Bits(reg::Space space);
  static uint16_t Size(reg::Space space);

  uint16_t Get(reg::Space s, uint16_t address) const;
  void Set(reg::Space s, uint16_t address, uint16_t value);
  uint32_t GetU32(reg::Space s, uint16_t address) const;
  void SetU32(reg::Space s, uint16_t address, uint32_t value);
  int32_t GetI32(reg::Space s, uint16_t address) const { return static_cast<int32_t>(GetU32(s, address)); }
  void SetI32(reg::Space s, uint16_t address, int32_t v) { SetU32(s, address, static_cast<uint32_t>(v)); }
  void SetU64(reg::Space s, uint16_t address, uint64_t value);
  bool GetBit(reg::Space s, uint16_t address) const;
  void SetBit(reg::Space s, uint16_t address, bool value);

  // The value of a plain register as its descriptor's type says (sign-extended for I16/I32).
  int64_t Value(const reg::Descriptor& d) const;

 private:
  uint16_t ir_[kInputRegisters];
  uint16_t hr_[kHoldingRegisters];
  uint8_t co_[kCoils];
  uint8_t di_[kDiscreteInputs];
};

}  // namespace phenorig::fw

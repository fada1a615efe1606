#include "register_bank.hpp"

namespace phenorig::fw {

using reg::Space;

void RegisterBank::LoadDefaults() {
  for (uint16_t& w : ir_) w = 0;
  for (uint16_t& w : hr_) w = 0;
  for (uint8_t& b : co_) b = 0;
  for (uint8_t& b : di_) b = 0;
  for (const reg::Descriptor& d : reg::kDescriptors) {
    if (d.entries != 1) continue;
    if (d.type == reg::Type::BIT)
      SetBit(d.space, d.address, d.default_value != 0);
    else if (reg::WordsOf(d.type) == 2)
      SetU32(d.space, d.address, static_cast<uint32_t>(d.default_value));
    else
      Set(d.space, d.address, static_cast<uint16_t>(d.default_value));
  }
}

uint16_t* RegisterBank::Words(Space s) { return s == Space::IR ? ir_ : s == Space::HR ? hr_ : nullptr; }
uint8_t* RegisterBank::Bits(Space s) { return s == Space::CO ? co_ : s == Space::DI ? di_ : nullptr; }

uint16_t RegisterBank::Size(Space s) {
  switch (s) {
    case Space::IR: return kInputRegisters;
    case Space::HR: return kHoldingRegisters;
    case Space::CO: return kCoils;
    case Space::DI: return kDiscreteInputs;
  }
  return 0;
}

uint16_t RegisterBank::Get(Space s, uint16_t a) const {
  const uint16_t* w = s == Space::IR ? ir_ : hr_;
  return a < Size(s) ? w[a] : 0;
}

void RegisterBank::Set(Space s, uint16_t a, uint16_t v) {
  if (a < Size(s)) Words(s)[a] = v;
}

uint32_t RegisterBank::GetU32(Space s, uint16_t a) const {
  return (static_cast<uint32_t>(Get(s, a)) << 16) | Get(s, static_cast<uint16_t>(a + 1));
}

void RegisterBank::SetU32(Space s, uint16_t a, uint32_t v) {
  Set(s, a, static_cast<uint16_t>(v >> 16));
  Set(s, static_cast<uint16_t>(a + 1), static_cast<uint16_t>(v));
}

void RegisterBank::SetU64(Space s, uint16_t a, uint64_t v) {
  SetU32(s, a, static_cast<uint32_t>(v >> 32));
  SetU32(s, static_cast<uint16_t>(a + 2), static_cast<uint32_t>(v));
}

bool RegisterBank::GetBit(Space s, uint16_t a) const {
  const uint8_t* b = s == Space::CO ? co_ : di_;
  return a < Size(s) && b[a] != 0;
}

void RegisterBank::SetBit(Space s, uint16_t a, bool v) {
  if (a < Size(s)) Bits(s)[a] = v ? 1 : 0;
}

int64_t RegisterBank::Value(const reg::Descriptor& d) const {
  switch (d.type) {
    case reg::Type::U16: return Get(d.space, d.address);
    case reg::Type::I16: return static_cast<int16_t>(Get(d.space, d.address));
    case reg::Type::U32: return GetU32(d.space, d.address);
    case reg::Type::I32: return GetI32(d.space, d.address);
    case reg::Type::BIT: return GetBit(d.space, d.address) ? 1 : 0;
  }
  return 0;
}

}  // namespace phenorig::fw

// The register map as C++: constants and a descriptor table, both expanded from register_map.def.
// Freestanding (no library headers beyond <stdint.h>), so the firmware's MCU build can use it.
#pragma once
#include <stdint.h>

namespace phenorig::reg {

enum class Space : uint8_t { IR, HR, CO, DI };
enum class Type : uint8_t { U16, I16, U32, I32, BIT };
enum class Access : uint8_t { R, RW };

// One row of register_map.def. A block (the trigger log, the trigger list) is one row with
// entries > 1; a plain register has entries == 1.
struct Descriptor {
  Space space;
  uint16_t address;
  const char* name;
  Type type;
  const char* unit;
  double scale;
  Access access;
  int64_t min;
  int64_t max;
  int64_t default_value;
  uint16_t entries;
  uint16_t words_per_entry;
  const char* description;

  constexpr uint16_t Words() const { return static_cast<uint16_t>(entries * words_per_entry); }
  constexpr uint16_t End() const { return static_cast<uint16_t>(address + Words()); }
};

constexpr uint16_t WordsOf(Type t) { return (t == Type::U32 || t == Type::I32) ? 2 : 1; }

// Addresses: reg::IR_STATE, reg::HR_SPEED_MRPM, reg::CO_TRIGGER_TEST, reg::DI_HOMED, ...
#define PR_REG(sp, addr, NAME, type, unit, scale, access, mn, mx, def, desc) \
  inline constexpr uint16_t sp##_##NAME = addr;
#define PR_BLOCK(sp, addr, NAME, n, w, access, mn, mx, desc) \
  inline constexpr uint16_t sp##_##NAME = addr;                 \
  inline constexpr uint16_t sp##_##NAME##_ENTRIES = n;          \
  inline constexpr uint16_t sp##_##NAME##_WORDS = w;
#include "register_map.def"
#undef PR_REG
#undef PR_BLOCK

inline constexpr Descriptor kDescriptors[] = {
#define PR_REG(sp, addr, NAME, type, unit, scale, access, mn, mx, def, desc)                          \
  {Space::sp, addr, #NAME, Type::type, unit, scale, Access::access, mn, mx, def, 1, WordsOf(Type::type), \
   desc},
#define PR_BLOCK(sp, addr, NAME, n, w, access, mn, mx, desc) \
  {Space::sp, addr, #NAME, Type::U16, "", 1, Access::access, mn, mx, 0, n, w, desc},
#include "register_map.def"
#undef PR_REG
#undef PR_BLOCK
};
inline constexpr uint16_t kDescriptorCount = sizeof(kDescriptors) / sizeof(kDescriptors[0]);

// Number of addresses a space needs (one past its highest used address).
constexpr uint16_t SpaceSize(Space s) {
  uint16_t end = 0;
  for (const Descriptor& d : kDescriptors)
    if (d.space == s && d.End() > end) end = d.End();
  return end;
}

// The descriptor covering (space, address), or nullptr where the map has a hole.
constexpr const Descriptor* Find(Space s, uint16_t address) {
  for (const Descriptor& d : kDescriptors)
    if (d.space == s && address >= d.address && address < d.End()) return &d;
  return nullptr;
}

inline constexpr uint16_t kIdMagic = 0x5052;  // 'PR'
inline constexpr uint16_t kMapVersion = 2;  // 2: the climate registers

}  // namespace phenorig::reg

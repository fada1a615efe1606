// Where the host finds each register of the turntable map on the device in front of it.
//
// For our own firmware every register is where common/register_map.def puts it. A third-party
// PLC (the soybean rig in the source paper ran on one) keeps the same quantities elsewhere, often
// all in holding registers: the rig file's [turntable.profile] moves any register by name
// ("IR_STATE" = "HR:200"), so such a PLC is driven by configuration, not code.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "registers.hpp"
#include "util/result.hpp"

namespace phenorig::plc {

struct Location {
  reg::Space space;
  uint16_t address;
  bool operator==(const Location&) const = default;
};

class RegisterProfile {
 public:
  // Check the identification registers on connect (our firmware does; most PLCs do not have them).
  bool identify = true;

  // Moves the register `name` (IR_STATE, HR_SPEED_MRPM, ...) to `where` (HR:200, IR:12, or a bare
  // address for the same space). Blocks move as a whole.
  Result<void> Override(const std::string& name, const std::string& where);
  // Where the register at firmware address (space, address) really is.
  Location Locate(reg::Space space, uint16_t address) const;
  bool IsDefault() const { return moved_.empty(); }

 private:
  // Keyed by the register's first firmware address: (space, address) -> its new first address.
  std::map<std::pair<reg::Space, uint16_t>, Location> moved_;
};

const char* SpaceName(reg::Space space);

}  // namespace phenorig::plc

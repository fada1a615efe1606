#include "register_profile.hpp"

#include <charconv>

namespace phenorig::plc {

const char* SpaceName(reg::Space space) {
  switch (space) {
    case reg::Space::IR: return "IR";
    case reg::Space::HR: return "HR";
    case reg::Space::CO: return "CO";
    case reg::Space::DI: return "DI";
  }
  return "?";
}

Result<void> RegisterProfile::Override(const std::string& name, const std::string& where) {
  const reg::Descriptor* found = nullptr;
  for (const reg::Descriptor& d : reg::kDescriptors)
    if (SpaceName(d.space) + std::string("_") + d.name == name) found = &d;
  if (found == nullptr)
    return Fail(ErrorCode::kInvalidArgument, "unknown register '" + name +
                                                 "': use a name from common/REGISTERS.md with its space, e.g. IR_STATE");
  Location to{found->space, 0};
  std::string number = where;
  if (where.size() > 3 && where[2] == ':') {
    const std::string space = where.substr(0, 2);
    bool ok = false;
    for (reg::Space s : {reg::Space::IR, reg::Space::HR, reg::Space::CO, reg::Space::DI})
      if (space == SpaceName(s)) to.space = s, ok = true;
    if (!ok) return Fail(ErrorCode::kInvalidArgument, name + " = '" + where + "': space must be IR, HR, CO or DI");
    number = where.substr(3);
  }
  const bool bits_from = found->type == reg::Type::BIT;
  const bool bits_to = to.space == reg::Space::CO || to.space == reg::Space::DI;
  if (bits_from != bits_to)
    return Fail(ErrorCode::kInvalidArgument, name + " = '" + where + "': a " + (bits_from ? "bit" : "register") +
                                                 " cannot move to the " + SpaceName(to.space) + " space");
  unsigned value = 0;
  const auto [p, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (ec != std::errc() || p != number.data() + number.size() || value + found->Words() > 65536)
    return Fail(ErrorCode::kInvalidArgument, name + " = '" + where + "': not an address from 0 to 65535");
  to.address = static_cast<uint16_t>(value);
  moved_[{found->space, found->address}] = to;
  return {};
}

Location RegisterProfile::Locate(reg::Space space, uint16_t address) const {
  if (moved_.empty()) return {space, address};
  const reg::Descriptor* d = reg::Find(space, address);
  if (d == nullptr) return {space, address};
  const auto it = moved_.find({d->space, d->address});
  if (it == moved_.end()) return {space, address};
  return {it->second.space, static_cast<uint16_t>(it->second.address + (address - d->address))};
}

}  // namespace phenorig::plc

// Writes common/REGISTERS.md from common/register_map.def (through registers.hpp), so the
// document a PLC integrator reads is the table the firmware and the host are compiled from.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "protocol.hpp"
#include "registers.hpp"

namespace {

using phenorig::reg::Descriptor;
using phenorig::reg::Space;
using phenorig::reg::Type;

const char* TypeName(Type t) {
  switch (t) {
    case Type::U16: return "U16";
    case Type::I16: return "I16";
    case Type::U32: return "U32";
    case Type::I32: return "I32";
    case Type::BIT: return "bit";
  }
  return "?";
}

std::string Number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void Section(std::ostream& out, Space space, const char* title, const char* codes) {
  out << "\n## " << title << " (" << codes << ")\n\n";
  out << "| address | name | type | unit | scale | access | range | default | description |\n";
  out << "|---|---|---|---|---|---|---|---|---|\n";
  for (const Descriptor& d : phenorig::reg::kDescriptors) {
    if (d.space != space) continue;
    std::string address = std::to_string(d.address);
    if (d.Words() > 1) address += "-" + std::to_string(d.End() - 1);
    std::string type = TypeName(d.type);
    if (d.entries > 1) type = std::to_string(d.entries) + " x " + std::to_string(d.words_per_entry) + " words";
    out << "| " << address << " | " << d.name << " | " << type << " | " << d.unit << " | " << Number(d.scale)
        << " | " << (d.access == phenorig::reg::Access::RW ? "RW" : "R") << " | " << d.min << " to " << d.max << " | "
        << (d.entries > 1 ? "" : std::to_string(d.default_value)) << " | " << d.description << " |\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: gen-registers-md OUTPUT.md\n";
    return 2;
  }
  std::ostringstream out;
  out << "# Turntable controller register map\n\n"
      << "Generated from `common/register_map.def` by `tools/gen-registers-md` on every build: edit the table, "
         "not this file.\n\n"
      << "Map version " << phenorig::reg::kMapVersion << ". Addresses are zero-based protocol addresses. "
      << "32-bit values take two registers, high word first. A wire value times its scale is the value in its unit. "
      << "Reading or writing an address not listed here answers exception 2, writing a read-only register "
         "exception 2, a value outside its range exception 3, and a command or mechanics change the current "
         "state does not allow exception 6 (server busy), with the reason in IR LAST_REFUSAL.\n";
  Section(out, Space::IR, "Input registers", "function 4");
  Section(out, Space::HR, "Holding registers", "functions 3, 6, 16, 23");
  Section(out, Space::CO, "Coils", "functions 1, 5, 15");
  Section(out, Space::DI, "Discrete inputs", "function 2");
  out << "\n## Codes\n\n"
      << "State (IR STATE): 0 idle, 1 homing, 2 moving, 3 stopping, 4 fault.\n\n"
      << "Fault codes (IR FAULT_CODE; bit code-1 of IR FAULT_MASK): 1 e-stop input pressed, 2 e-stop commanded, "
         "3 homing timeout, 4 following error (stall), 5 host watchdog. Faults latch until command 7 clears them.\n\n"
      << "Refusals (IR LAST_REFUSAL, with exception 6): 1 moving, 2 fault latched, 3 not homed, 4 e-stop input active.\n\n"
      << "Modbus exceptions: 1 illegal function, 2 illegal data address, 3 illegal data value (also a frame whose "
         "length or byte count is wrong), 6 refused in the current state, 11 (TCP) unit id not served here.\n\n"
      << "Function codes served: 1, 2, 3, 4, 5, 6, 15, 16, 23.\n";
  static_assert(static_cast<int>(phenorig::Fault::kWatchdog) == 5, "update the fault list above");
  static_assert(static_cast<int>(phenorig::Refusal::kEstopActive) == 4, "update the refusal list above");

  // Rewrite only when the content changed, so an unchanged map does not dirty the tree.
  std::ifstream old(argv[1]);
  std::stringstream existing;
  existing << old.rdbuf();
  if (existing.str() == out.str()) return 0;
  std::ofstream file(argv[1]);
  file << out.str();
  return file ? 0 : 1;
}

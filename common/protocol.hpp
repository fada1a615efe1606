// Codes both sides put on the wire. Their numeric values are stable across versions: add, never
// renumber. Freestanding, like registers.hpp.
#pragma once
#include <stdint.h>

namespace phenorig {

// Controller state (IR STATE).
enum class State : uint16_t { kIdle = 0, kHoming = 1, kMoving = 2, kStopping = 3, kFault = 4 };

// Commands (HR COMMAND).
enum class Command : uint16_t {
  kNone = 0,
  kHome = 1,
  kGoto = 2,
  kMoveRelative = 3,
  kRotate = 4,
  kStop = 5,
  kEmergencyStop = 6,
  kClearFaults = 7,
  kSetZero = 8,
};

// Latched faults (IR FAULT_CODE; bit code-1 of IR FAULT_MASK).
enum class Fault : uint16_t {
  kNone = 0,
  kEstopInput = 1,       // the e-stop input was pressed
  kEstopCommand = 2,     // the host sent an e-stop command
  kHomingTimeout = 3,    // the home sensor was not found in time
  kFollowingError = 4,   // the measured position fell behind: stall or blocked table
  kWatchdog = 5,         // the host went silent while the table moved
};
inline constexpr uint16_t kFaultCount = 5;
// A fault's bit in IR FAULT_MASK: fault k is bit k - 1.
constexpr uint16_t FaultBit(Fault f) { return static_cast<uint16_t>(1u << (static_cast<uint16_t>(f) - 1)); }

// Why a write was refused with exception 6 (IR LAST_REFUSAL).
enum class Refusal : uint16_t { kNone = 0, kMoving = 1, kFaultLatched = 2, kNotHomed = 3, kEstopActive = 4 };

// Firmware result codes; each maps onto one Modbus exception code (its value).
enum class Status : uint8_t {
  kOk = 0,
  kIllegalFunction = 1,  // function code not supported
  kIllegalAddress = 2,   // an address in the request is not in the map, or is read-only
  kIllegalValue = 3,     // a value, a quantity or the frame's length is out of range
  kDeviceFailure = 4,
  kRefusedInState = 6,   // "server device busy": the command is not allowed in the current state
};

// Bits of IR FLAGS.
namespace flag {
inline constexpr uint16_t kHomed = 1u << 0;
inline constexpr uint16_t kMoving = 1u << 1;
inline constexpr uint16_t kHomeSensor = 1u << 2;
inline constexpr uint16_t kEstopInput = 1u << 3;
inline constexpr uint16_t kFault = 1u << 4;
inline constexpr uint16_t kTriggerLine = 1u << 5;
inline constexpr uint16_t kDriveEnabled = 1u << 6;
}  // namespace flag

inline constexpr uint16_t kFirmwareMajor = 0;
inline constexpr uint16_t kFirmwareMinor = 1;

}  // namespace phenorig

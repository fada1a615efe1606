// The host's side of the turntable link: a Modbus client (libmodbus, TCP or RTU) that speaks the
// register map of common/register_map.def, through a RegisterProfile for third-party PLCs.
//
// Every call returns a Result. Transient failures (timeouts, a reset connection, a bad CRC) are
// retried with exponential backoff and a reconnect; a Modbus exception is an answer and is not.
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "endpoint.hpp"
#include "protocol.hpp"
#include "register_profile.hpp"
#include "util/result.hpp"

typedef struct _modbus modbus_t;

namespace phenorig::plc {

struct ClientOptions {
  Endpoint endpoint;
  RegisterProfile profile;
  int timeout_ms = 500;   // per request
  int retries = 3;        // further tries after the first, each after a doubled backoff
  int backoff_ms = 50;
  int poll_interval_ms = 50;  // while waiting for motion; must stay well under the watchdog
};

struct Identity {
  uint16_t map_version = 0;
  uint16_t firmware_major = 0;
  uint16_t firmware_minor = 0;
};

struct TurntableStatus {
  State state = State::kIdle;
  Fault fault = Fault::kNone;
  uint16_t fault_mask = 0;
  uint16_t flags = 0;
  int32_t position_steps = 0;
  double angle_deg = 0;
  double speed_rpm = 0;
  uint32_t steps_per_rev = 0;
  uint32_t trigger_count = 0;
  uint32_t triggers_planned = 0;
  uint32_t uptime_ms = 0;
  uint16_t command_seq = 0;
  Refusal last_refusal = Refusal::kNone;

  bool homed() const { return flags & flag::kHomed; }
  bool moving() const { return flags & flag::kMoving; }
};

// The air beside the plants, from the controller's climate registers (map version 2).
enum class SensorState : uint16_t { kOk = 0, kAbsent = 1, kFault = 2 };
const char* SensorStateName(SensorState s);
struct ClimateStatus {
  SensorState temperature = SensorState::kAbsent;
  double temperature_c = 0;  // meaningful when ok
  SensorState humidity = SensorState::kAbsent;
  double humidity_pct = 0;
};

struct TriggerPulse {
  uint32_t index = 0;          // 0 for the first pulse of a rotation
  int32_t position_steps = 0;  // absolute commanded position when it fired
  double angle_deg = 0;        // table angle in [0, 360)
  uint64_t time_us = 0;        // controller clock
};

struct RotationPlan {
  double rpm = 1.2;
  uint16_t turns = 1;
  uint16_t triggers_per_turn = 36;  // evenly spaced; 0 uses angles_deg
  double offset_deg = 0;
  std::vector<double> angles_deg;   // explicit angles from the start, at most 64
  bool negative = false;
};

struct WaitCallbacks {
  std::function<void(const TurntableStatus&)> on_status;
  std::function<void(const TriggerPulse&)> on_pulse;
};

const char* StateName(State state);
const char* FaultName(Fault fault);
// What the operator does about a latched fault, in a sentence ("" for none).
const char* FaultAction(Fault fault);
const char* RefusalText(Refusal refusal);

class TurntableClient {
 public:
  static Result<std::unique_ptr<TurntableClient>> Connect(const ClientOptions& options);
  ~TurntableClient();
  TurntableClient(const TurntableClient&) = delete;
  TurntableClient& operator=(const TurntableClient&) = delete;

  const Identity& identity() const { return identity_; }
  std::string url() const { return options_.endpoint.ToUrl(); }

  Result<TurntableStatus> ReadStatus();
  // Temperature and humidity with their sensor's state (a PLC profile may move these registers too).
  Result<ClimateStatus> ReadClimate();
  Result<void> Home();
  Result<void> StartRotation(const RotationPlan& plan);
  Result<void> Goto(double angle_deg, bool negative, double rpm);
  Result<void> MoveBy(double delta_deg, double rpm);
  Result<void> Stop();
  Result<void> EmergencyStop();
  Result<void> ClearFaults();
  Result<void> SetWatchdog(uint16_t ms);

  // Pulses from next_index on, which is then advanced past them. Fails when the ring has already
  // overwritten a pulse that was not read.
  Result<std::vector<TriggerPulse>> ReadTriggers(uint32_t& next_index, uint32_t steps_per_rev);
  // Polls until the table stands still. A fault latched meanwhile is an error naming it.
  Result<TurntableStatus> WaitUntilIdle(std::chrono::milliseconds timeout, const WaitCallbacks& callbacks,
                                        uint32_t first_pulse = 0);

  // Raw register access at firmware addresses, relocated through the profile.
  Result<std::vector<uint16_t>> ReadWords(reg::Space space, uint16_t address, uint16_t count);
  Result<void> WriteWords(uint16_t address, const std::vector<uint16_t>& values);
  Result<void> WriteCoil(uint16_t address, bool value);

 private:
  explicit TurntableClient(const ClientOptions& options) : options_(options) {}
  Result<void> Open();
  Result<void> Identify();
  // Runs one Modbus request with retries; fn returns libmodbus's rc and sets errno on failure.
  Result<int> Transact(const std::string& what, const std::function<int(modbus_t*)>& fn);
  Result<void> SendCommand(Command command, const char* what);
  Result<void> WriteSpeed(double rpm);

  ClientOptions options_;
  modbus_t* ctx_ = nullptr;
  Identity identity_;
};

}  // namespace phenorig::plc

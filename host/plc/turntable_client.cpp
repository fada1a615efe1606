#include "turntable_client.hpp"

#include <modbus/modbus.h>

#include <cerrno>
#include <cmath>
#include <thread>

namespace phenorig::plc {

using reg::Space;

const char* StateName(State s) {
  switch (s) {
    case State::kIdle: return "idle";
    case State::kHoming: return "homing";
    case State::kMoving: return "moving";
    case State::kStopping: return "stopping";
    case State::kFault: return "fault";
  }
  return "unknown";
}

const char* FaultName(Fault f) {
  switch (f) {
    case Fault::kNone: return "none";
    case Fault::kEstopInput: return "e-stop pressed";
    case Fault::kEstopCommand: return "e-stop commanded";
    case Fault::kHomingTimeout: return "home sensor not found in time";
    case Fault::kFollowingError: return "following error (table stalled or blocked)";
    case Fault::kWatchdog: return "host watchdog (no Modbus traffic while moving)";
  }
  return "unknown fault";
}

const char* FaultAction(Fault f) {
  switch (f) {
    case Fault::kNone: return "";
    case Fault::kEstopInput: return "release the e-stop button, then clear the fault and home the table";
    case Fault::kEstopCommand: return "clear the fault, then home the table";
    case Fault::kHomingTimeout: return "check the home sensor and its cable, clear the fault and home again";
    case Fault::kFollowingError: return "check that nothing blocks or drags on the table, clear the fault and home it";
    case Fault::kWatchdog: return "the host stopped talking mid-turn: clear the fault and home the table";
  }
  return "clear the fault and home the table";
}

const char* RefusalText(Refusal r) {
  switch (r) {
    case Refusal::kNone: return "no reason given";
    case Refusal::kMoving: return "the table is moving (stop it first)";
    case Refusal::kFaultLatched: return "a fault is latched (see 'phenorig turntable status', then 'clear')";
    case Refusal::kNotHomed: return "the table is not homed (run 'phenorig turntable home')";
    case Refusal::kEstopActive: return "the e-stop is pressed (release it first)";
  }
  return "unknown reason";
}

namespace {

bool IsModbusException(int e) { return e > MODBUS_ENOBASE && e <= MODBUS_ENOBASE + MODBUS_EXCEPTION_GATEWAY_TARGET; }

uint16_t ToWire(double value, double scale) { return static_cast<uint16_t>(std::lround(value / scale)); }

// An angle in [0, 360), as centidegrees in [0, 36000).
uint16_t WrappedCentidegrees(double deg) {
  const double wrapped = std::fmod(std::fmod(deg, 360.0) + 360.0, 360.0);
  return static_cast<uint16_t>(ToWire(wrapped, 0.01) % 36000);
}

// A signed 32-bit value as the map stores it: high word first.
std::vector<uint16_t> Words32(int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  return {static_cast<uint16_t>(u >> 16), static_cast<uint16_t>(u)};
}

}  // namespace

TurntableClient::~TurntableClient() {
  if (ctx_ != nullptr) {
    modbus_close(ctx_);
    modbus_free(ctx_);
  }
}

Result<std::unique_ptr<TurntableClient>> TurntableClient::Connect(const ClientOptions& options) {
  std::unique_ptr<TurntableClient> c(new TurntableClient(options));
  if (auto ok = c->Open(); !ok) return tl::unexpected(ok.error());
  if (auto ok = c->Identify(); !ok) return tl::unexpected(ok.error());
  return c;
}

Result<void> TurntableClient::Open() {
  const Endpoint& ep = options_.endpoint;
  if (ctx_ != nullptr) {
    modbus_close(ctx_);
    modbus_free(ctx_);
    ctx_ = nullptr;
  }
  ctx_ = ep.kind == Endpoint::Kind::kTcp
             ? modbus_new_tcp_pi(ep.host.c_str(), std::to_string(ep.port).c_str())  // resolves host names too
             : modbus_new_rtu(ep.device.c_str(), ep.baud, ep.parity, ep.data_bits, ep.stop_bits);
  if (ctx_ == nullptr) return Fail(ErrorCode::kInvalidArgument, "cannot use " + ep.ToUrl() + ": " + modbus_strerror(errno));
  modbus_set_slave(ctx_, ep.unit_id);
  modbus_set_response_timeout(ctx_, options_.timeout_ms / 1000, (options_.timeout_ms % 1000) * 1000);
  if (modbus_connect(ctx_) != 0)
    return Fail(ErrorCode::kConnection, "cannot connect to the turntable at " + ep.ToUrl() + ": " + modbus_strerror(errno));
  return {};
}

Result<int> TurntableClient::Transact(const std::string& what, const std::function<int(modbus_t*)>& fn) {
  int delay_ms = options_.backoff_ms;
  std::string last;
  for (int attempt = 0; attempt <= options_.retries; ++attempt) {
    if (attempt > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      delay_ms *= 2;
      if (auto ok = Open(); !ok) {
        last = ok.error().message;
        continue;
      }
    }
    errno = 0;
    const int rc = fn(ctx_);
    if (rc >= 0) return rc;
    const int e = errno;
    if (IsModbusException(e)) {
      const int code = e - MODBUS_ENOBASE;
      if (code == MODBUS_EXCEPTION_SLAVE_OR_SERVER_BUSY) return Fail(ErrorCode::kRefused, what);
      return Fail(ErrorCode::kProtocol, what + ": the turntable answered Modbus exception " + std::to_string(code) +
                                            " (" + modbus_strerror(e) + ")");
    }
    last = modbus_strerror(e);
    if (options_.endpoint.kind == Endpoint::Kind::kRtu) modbus_flush(ctx_);
  }
  return Fail(last.find("timed out") != std::string::npos ? ErrorCode::kTimeout : ErrorCode::kConnection,
              what + ": no answer from the turntable at " + options_.endpoint.ToUrl() + " after " +
                  std::to_string(options_.retries + 1) + " tries (" + last + ")");
}

Result<std::vector<uint16_t>> TurntableClient::ReadWords(Space space, uint16_t address, uint16_t count) {
  std::vector<uint16_t> out(count);
  uint16_t i = 0;
  while (i < count) {
    // Group addresses that stay consecutive in one space after relocation into one request.
    const Location first = options_.profile.Locate(space, static_cast<uint16_t>(address + i));
    uint16_t n = 1;
    while (i + n < count && n < MODBUS_MAX_READ_REGISTERS) {
      const Location next = options_.profile.Locate(space, static_cast<uint16_t>(address + i + n));
      if (next.space != first.space || next.address != first.address + n) break;
      ++n;
    }
    uint16_t* dest = out.data() + i;
    const std::string what = std::string("reading ") + SpaceName(first.space) + " " + std::to_string(first.address) +
                             (n > 1 ? "-" + std::to_string(first.address + n - 1) : "");
    auto rc = Transact(what, [&](modbus_t* ctx) {
      return first.space == Space::IR ? modbus_read_input_registers(ctx, first.address, n, dest)
                                      : modbus_read_registers(ctx, first.address, n, dest);
    });
    if (!rc) return tl::unexpected(rc.error());
    i = static_cast<uint16_t>(i + n);
  }
  return out;
}

Result<void> TurntableClient::WriteWords(uint16_t address, const std::vector<uint16_t>& values) {
  size_t i = 0;
  while (i < values.size()) {
    const Location first = options_.profile.Locate(Space::HR, static_cast<uint16_t>(address + i));
    uint16_t n = 1;
    while (i + n < values.size() && n < MODBUS_MAX_WRITE_REGISTERS) {
      const Location next = options_.profile.Locate(Space::HR, static_cast<uint16_t>(address + i + n));
      if (next.space != first.space || next.address != first.address + n) break;
      ++n;
    }
    const uint16_t* src = values.data() + i;
    const std::string what = "writing HR " + std::to_string(first.address);
    auto rc = Transact(what, [&](modbus_t* ctx) {
      return n == 1 ? modbus_write_register(ctx, first.address, src[0]) : modbus_write_registers(ctx, first.address, n, src);
    });
    if (!rc) return tl::unexpected(rc.error());
    i += n;
  }
  return {};
}

Result<void> TurntableClient::WriteCoil(uint16_t address, bool value) {
  const Location at = options_.profile.Locate(Space::CO, address);
  auto rc = Transact("writing coil " + std::to_string(at.address),
                     [&](modbus_t* ctx) { return modbus_write_bit(ctx, at.address, value ? 1 : 0); });
  if (!rc) return tl::unexpected(rc.error());
  return {};
}

Result<void> TurntableClient::Identify() {
  if (!options_.profile.identify) return {};
  auto words = ReadWords(Space::IR, reg::IR_ID_MAGIC, 4);
  if (!words) return tl::unexpected(words.error());
  const auto& w = *words;
  if (w[0] != reg::kIdMagic)
    return Fail(ErrorCode::kProtocol, options_.endpoint.ToUrl() + " is not a phenorig turntable controller (IR 0 reads 0x" +
                                          [&] { char b[8]; std::snprintf(b, sizeof b, "%04X", w[0]); return std::string(b); }() +
                                          ", expected 0x5052); for a third-party PLC set identify = false in its profile");
  if (w[1] != reg::kMapVersion)
    return Fail(ErrorCode::kProtocol, "the turntable at " + options_.endpoint.ToUrl() + " speaks register map version " +
                                          std::to_string(w[1]) + ", this host speaks version " +
                                          std::to_string(reg::kMapVersion) + ": update one of them");
  identity_ = {w[1], w[2], w[3]};
  return {};
}

const char* SensorStateName(SensorState s) {
  switch (s) {
    case SensorState::kOk: return "ok";
    case SensorState::kAbsent: return "absent";
    case SensorState::kFault: return "fault";
  }
  return "fault";
}

Result<ClimateStatus> TurntableClient::ReadClimate() {
  auto words = ReadWords(Space::IR, reg::IR_TEMPERATURE_STATUS, reg::IR_HUMIDITY_CPCT - reg::IR_TEMPERATURE_STATUS + 1);
  if (!words) return tl::unexpected(words.error());
  const auto& w = *words;
  auto state = [](uint16_t v) { return v <= 2 ? static_cast<SensorState>(v) : SensorState::kFault; };
  ClimateStatus c;
  c.temperature = state(w[0]);
  c.temperature_c = static_cast<int16_t>(w[1]) * 0.01;
  c.humidity = state(w[2]);
  c.humidity_pct = w[3] * 0.01;
  return c;
}

Result<TurntableStatus> TurntableClient::ReadStatus() {
  constexpr uint16_t first = reg::IR_STATE, last = reg::IR_LAST_REFUSAL;
  auto words = ReadWords(Space::IR, first, last - first + 1);
  if (!words) return tl::unexpected(words.error());
  const auto at = [&](uint16_t a) { return (*words)[a - first]; };
  const auto at32 = [&](uint16_t a) { return (static_cast<uint32_t>(at(a)) << 16) | at(static_cast<uint16_t>(a + 1)); };
  TurntableStatus s;
  s.state = static_cast<State>(at(reg::IR_STATE));
  s.fault = static_cast<Fault>(at(reg::IR_FAULT_CODE));
  s.fault_mask = at(reg::IR_FAULT_MASK);
  s.flags = at(reg::IR_FLAGS);
  s.position_steps = static_cast<int32_t>(at32(reg::IR_POSITION_STEPS));
  s.angle_deg = at(reg::IR_ANGLE_CDEG) * 0.01;
  s.speed_rpm = static_cast<int16_t>(at(reg::IR_SPEED_MRPM)) * 0.001;
  s.steps_per_rev = at32(reg::IR_STEPS_PER_REV);
  s.trigger_count = at32(reg::IR_TRIGGER_COUNT);
  s.triggers_planned = at32(reg::IR_TRIGGERS_PLANNED);
  s.uptime_ms = at32(reg::IR_UPTIME_MS);
  s.command_seq = at(reg::IR_COMMAND_SEQ);
  s.last_refusal = static_cast<Refusal>(at(reg::IR_LAST_REFUSAL));
  return s;
}

Result<void> TurntableClient::SendCommand(Command command, const char* what) {
  auto before = ReadStatus();
  if (!before) return tl::unexpected(before.error());
  auto written = WriteWords(reg::HR_COMMAND, {static_cast<uint16_t>(command)});
  if (written) return {};
  if (written.error().code == ErrorCode::kRefused) {
    auto words = ReadWords(Space::IR, reg::IR_LAST_REFUSAL, 1);
    const Refusal why = words ? static_cast<Refusal>((*words)[0]) : Refusal::kNone;
    return Fail(ErrorCode::kRefused, std::string("the turntable refused '") + what + "': " + RefusalText(why));
  }
  // The write may have arrived although its answer did not: the command counter says.
  if (auto after = ReadStatus(); after && after->command_seq != before->command_seq) return {};
  return tl::unexpected(written.error());
}

Result<void> TurntableClient::WriteSpeed(double rpm) {
  if (!(rpm >= 0.1 && rpm <= 3.0))
    return Fail(ErrorCode::kInvalidArgument, "speed " + std::to_string(rpm) + " rpm is outside 0.1 to 3.0 rpm");
  return WriteWords(reg::HR_SPEED_MRPM, {ToWire(rpm, 0.001)});
}

Result<void> TurntableClient::Home() { return SendCommand(Command::kHome, "home"); }

Result<void> TurntableClient::StartRotation(const RotationPlan& plan) {
  if (plan.turns < 1 || plan.turns > 1000)
    return Fail(ErrorCode::kInvalidArgument, "turns must be 1 to 1000, not " + std::to_string(plan.turns));
  if (plan.triggers_per_turn > 720)
    return Fail(ErrorCode::kInvalidArgument, "at most 720 triggers per turn, not " + std::to_string(plan.triggers_per_turn));
  if (plan.triggers_per_turn == 0 && plan.angles_deg.size() > 64)
    return Fail(ErrorCode::kInvalidArgument, "at most 64 explicit trigger angles, not " + std::to_string(plan.angles_deg.size()));
  if (auto ok = WriteSpeed(plan.rpm); !ok) return ok;
  if (auto ok = WriteWords(reg::HR_TURNS, {plan.turns, static_cast<uint16_t>(plan.negative ? 1 : 0),
                                           plan.triggers_per_turn, WrappedCentidegrees(plan.offset_deg)});
      !ok)
    return ok;
  if (plan.triggers_per_turn == 0) {
    std::vector<uint16_t> list;
    for (double a : plan.angles_deg) list.push_back(WrappedCentidegrees(a));
    if (!list.empty())
      if (auto ok = WriteWords(reg::HR_TRIGGER_LIST, list); !ok) return ok;
    if (auto ok = WriteWords(reg::HR_TRIGGER_LIST_LEN, {static_cast<uint16_t>(list.size())}); !ok) return ok;
  }
  return SendCommand(Command::kRotate, "rotate");
}

Result<void> TurntableClient::Goto(double angle_deg, bool negative, double rpm) {
  if (auto ok = WriteSpeed(rpm); !ok) return ok;
  if (auto ok = WriteWords(reg::HR_TARGET_CDEG, Words32(WrappedCentidegrees(angle_deg))); !ok) return ok;
  if (auto ok = WriteWords(reg::HR_DIRECTION, {static_cast<uint16_t>(negative ? 1 : 0)}); !ok) return ok;
  return SendCommand(Command::kGoto, "goto");
}

Result<void> TurntableClient::MoveBy(double delta_deg, double rpm) {
  if (!(std::fabs(delta_deg) <= 360000))
    return Fail(ErrorCode::kInvalidArgument, "a relative move is at most 1000 turns");
  if (auto ok = WriteSpeed(rpm); !ok) return ok;
  if (auto ok = WriteWords(reg::HR_TARGET_CDEG, Words32(static_cast<int32_t>(std::lround(delta_deg * 100)))); !ok)
    return ok;
  return SendCommand(Command::kMoveRelative, "move");
}

Result<void> TurntableClient::Stop() { return SendCommand(Command::kStop, "stop"); }
Result<void> TurntableClient::EmergencyStop() { return SendCommand(Command::kEmergencyStop, "e-stop"); }
Result<void> TurntableClient::ClearFaults() { return SendCommand(Command::kClearFaults, "clear"); }
Result<void> TurntableClient::SetWatchdog(uint16_t ms) { return WriteWords(reg::HR_WATCHDOG_MS, {ms}); }

Result<std::vector<TriggerPulse>> TurntableClient::ReadTriggers(uint32_t& next_index, uint32_t steps_per_rev) {
  auto count_words = ReadWords(Space::IR, reg::IR_TRIGGER_COUNT, 2);
  if (!count_words) return tl::unexpected(count_words.error());
  const uint32_t count = (static_cast<uint32_t>((*count_words)[0]) << 16) | (*count_words)[1];
  constexpr uint32_t kRing = reg::IR_TRIGGER_LOG_ENTRIES, kWords = reg::IR_TRIGGER_LOG_WORDS;
  std::vector<TriggerPulse> pulses;
  if (count < next_index) next_index = 0;  // a new rotation restarted the count
  if (count - next_index > kRing)
    return Fail(ErrorCode::kProtocol, "trigger pulses " + std::to_string(next_index) + " to " +
                                          std::to_string(count - kRing - 1) + " were overwritten before they were read "
                                          "(poll faster or fire fewer pulses per second)");
  while (next_index < count) {
    // Read up to the end of the ring or 15 entries (125 registers), whichever comes first.
    const uint32_t slot = next_index % kRing;
    const uint32_t n = std::min({count - next_index, kRing - slot, static_cast<uint32_t>(MODBUS_MAX_READ_REGISTERS / kWords)});
    auto words = ReadWords(Space::IR, static_cast<uint16_t>(reg::IR_TRIGGER_LOG + slot * kWords),
                           static_cast<uint16_t>(n * kWords));
    if (!words) return tl::unexpected(words.error());
    for (uint32_t k = 0; k < n; ++k) {
      const uint16_t* e = words->data() + k * kWords;
      TriggerPulse p;
      p.index = (static_cast<uint32_t>(e[0]) << 16) | e[1];
      p.position_steps = static_cast<int32_t>((static_cast<uint32_t>(e[2]) << 16) | e[3]);
      p.time_us = (static_cast<uint64_t>(e[4]) << 48) | (static_cast<uint64_t>(e[5]) << 32) |
                  (static_cast<uint64_t>(e[6]) << 16) | e[7];
      if (p.index != next_index + k)
        return Fail(ErrorCode::kProtocol, "trigger log entry " + std::to_string(slot + k) + " holds pulse " +
                                              std::to_string(p.index) + ", expected " + std::to_string(next_index + k));
      const int64_t spr = steps_per_rev > 0 ? steps_per_rev : 1;
      const int64_t in_turn = ((p.position_steps % spr) + spr) % spr;
      p.angle_deg = 360.0 * static_cast<double>(in_turn) / static_cast<double>(spr);
      pulses.push_back(p);
    }
    next_index += n;
  }
  return pulses;
}

Result<TurntableStatus> TurntableClient::WaitUntilIdle(std::chrono::milliseconds timeout, const WaitCallbacks& cb,
                                                       uint32_t first_pulse) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  uint32_t next_pulse = first_pulse;
  for (;;) {
    auto status = ReadStatus();
    if (!status) return status;
    if (cb.on_pulse && status->trigger_count > next_pulse) {
      auto pulses = ReadTriggers(next_pulse, status->steps_per_rev);
      if (!pulses) return tl::unexpected(pulses.error());
      for (const TriggerPulse& p : *pulses) cb.on_pulse(p);
    }
    if (cb.on_status) cb.on_status(*status);
    if (status->state == State::kFault)
      return Fail(ErrorCode::kDeviceFault, std::string("the turntable stopped with a fault: ") + FaultName(status->fault) +
                                               " at " + std::to_string(status->angle_deg) + " deg");
    if (status->state == State::kIdle && !status->moving()) return status;
    if (std::chrono::steady_clock::now() > deadline)
      return Fail(ErrorCode::kTimeout, "the turntable is still " + std::string(StateName(status->state)) + " after " +
                                           std::to_string(timeout.count() / 1000) + " s");
    std::this_thread::sleep_for(std::chrono::milliseconds(options_.poll_interval_ms));
  }
}

}  // namespace phenorig::plc

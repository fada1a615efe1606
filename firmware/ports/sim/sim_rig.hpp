// The turntable controller running on simulated hardware in virtual time, served over real
// Modbus (libmodbus). turntable-sim wraps it in a process; rig-sim embeds it beside the camera.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <tl/expected.hpp>

#include "core/controller.hpp"
#include "core/register_bank.hpp"
#include "ports/server/modbus_server.hpp"
#include "sim_board.hpp"

namespace phenorig::fw::sim {

struct SimRigOptions {
  ServerOptions server;
  double time_scale = 1.0;      // virtual seconds per real second (slower if the machine cannot keep up)
  double home_at_deg = 37.5;    // where the home flag really is, unknown to the controller
  double home_width_deg = 2.0;
  double lag_tau_s = 0.01;      // how far the table lags its step train
  bool encoder = true;          // without one the following-error check is off
  SimFaults faults;
  SimClimateOptions climate;
  std::optional<double> drop_link_at_s;  // the Modbus link goes dead at this virtual time ...
  std::optional<double> drop_link_for_s; // ... for this long (for ever when unset)
};

class SimRig {
 public:
  static tl::expected<std::unique_ptr<SimRig>, std::string> Create(const SimRigOptions& options);

  // One control period of virtual time.
  void Tick();
  // Serves Modbus and advances virtual time at time_scale x real time until stop is set.
  void Run(const std::atomic<bool>& stop);

  uint64_t now_us() const { return now_us_; }
  Controller& controller() { return *controller_; }
  RegisterBank& bank() { return bank_; }
  SimMotor& motor() { return motor_; }
  SimTriggerLine& trigger_line() { return trigger_; }
  ModbusServer& server() { return *server_; }
  std::string Describe() const;

 private:
  explicit SimRig(const SimRigOptions& options);
  void ApplyScheduledFaults();

  SimRigOptions options_;
  RegisterBank bank_;
  SimMotor motor_;
  SimHomeSensor home_;
  SimButton estop_;
  SimTriggerLine trigger_;
  SimClimate climate_;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<ModbusServer> server_;
  uint64_t now_us_ = 0;
};

}  // namespace phenorig::fw::sim

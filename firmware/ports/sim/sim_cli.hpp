// The simulated table's command-line options (motor, home flag, injected faults), shared by
// turntable-sim and rig-sim so both take the same flags with the same meaning.
#pragma once
#include <CLI/CLI.hpp>

#include "sim_rig.hpp"

namespace phenorig::fw::sim {

inline void AddSimulationOptions(CLI::App& app, SimRigOptions& o) {
  app.add_option("--time-scale", o.time_scale, "Run K times faster than real time")->capture_default_str();
  app.add_option("--home-at-deg", o.home_at_deg, "Physical angle of the home flag")->capture_default_str();
  app.add_flag_callback("--no-encoder", [&o] { o.encoder = false; },
                        "Simulate a motor without encoder feedback (no stall detection)");
  app.add_option("--stall-at-deg", o.faults.stall_at_deg, "Fault: the table jams at this angle");
  app.add_option("--estop-at-s", o.faults.estop_at_s, "Fault: the e-stop is pressed at this virtual time");
  app.add_option("--estop-release-s", o.faults.estop_release_s, "... and released at this one");
  app.add_option("--drop-link-at-s", o.drop_link_at_s, "Fault: the Modbus link goes dead at this virtual time");
  app.add_option("--drop-link-for-s", o.drop_link_for_s, "... for this long (default: for ever)");
  app.add_option("--climate", o.climate.mode, "The air sensor: ok, absent, fault or temperature-only")
      ->check(CLI::IsMember({"ok", "absent", "fault", "temperature-only"}))
      ->capture_default_str();
  app.add_option("--climate-mean-c", o.climate.mean_c, "Daily mean air temperature (coldest at dawn, t = 0)")->capture_default_str();
  app.add_option("--climate-amplitude-c", o.climate.amplitude_c, "Half the daily temperature range")->capture_default_str();
  app.add_option("--climate-day-s", o.climate.day_s, "Virtual seconds per day (shorter compresses a season)")->capture_default_str();
  app.add_option("--climate-fault-at-s", o.climate.fault_at_s, "Fault: the air sensor fails at this virtual time");
  app.add_option("--climate-origin-unix", o.climate.origin_unix,
                 "The air follows a season clock of its own: t = 0 (dawn) at this real Unix time (as phenorigd's --clock-origin)");
  app.add_option("--climate-clock-scale", o.climate.clock_scale, "... running this many times as fast as the wall clock (phenorigd's --clock-scale)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

}  // namespace phenorig::fw::sim

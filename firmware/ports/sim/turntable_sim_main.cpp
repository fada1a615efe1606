// turntable-sim: the turntable controller firmware on simulated hardware, served over Modbus.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <iostream>

#include "sim_rig.hpp"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace phenorig::fw;
  sim::SimRigOptions opts;
  std::string tcp, parity = "E";
  std::optional<double> stall, estop, estop_release, drop, drop_for;
  CLI::App app{"Turntable controller firmware on simulated hardware (motor, home sensor, e-stop, trigger line)"};
  app.add_option("--modbus-tcp", tcp, "Serve Modbus TCP on HOST:PORT (port 0 picks a free one)");
  app.add_option("--modbus-rtu", opts.server.rtu_device, "Serve Modbus RTU on this serial device or pty");
  app.add_option("--baud", opts.server.baud, "RTU baud rate")->capture_default_str();
  app.add_option("--parity", parity, "RTU parity: N, E or O")->check(CLI::IsMember({"N", "E", "O"}))->capture_default_str();
  app.add_option("--stop-bits", opts.server.stop_bits, "RTU stop bits")->check(CLI::Range(1, 2))->capture_default_str();
  app.add_option("--unit-id", opts.server.unit_id, "Modbus unit (slave) id")->check(CLI::Range(1, 247))->capture_default_str();
  app.add_option("--time-scale", opts.time_scale, "Run K times faster than real time")->capture_default_str();
  app.add_option("--home-at-deg", opts.home_at_deg, "Physical angle of the home flag")->capture_default_str();
  bool no_encoder = false;
  app.add_flag("--no-encoder", no_encoder, "Simulate a motor without encoder feedback (no stall detection)");
  app.add_option("--stall-at-deg", stall, "Fault: the table jams at this angle");
  app.add_option("--estop-at-s", estop, "Fault: the e-stop is pressed at this virtual time");
  app.add_option("--estop-release-s", estop_release, "... and released at this one");
  app.add_option("--drop-link-at-s", drop, "Fault: the Modbus link goes dead at this virtual time");
  app.add_option("--drop-link-for-s", drop_for, "... for this long (default: for ever)");
  app.footer("Exactly one of --modbus-tcp and --modbus-rtu. Prints one 'serving ...' line when ready.");
  CLI11_PARSE(app, argc, argv);

  if (tcp.empty() == opts.server.rtu_device.empty()) {
    std::cerr << "turntable-sim: give exactly one of --modbus-tcp HOST:PORT and --modbus-rtu DEVICE\n";
    return 2;
  }
  if (!tcp.empty()) {
    if (auto ok = ParseHostPort(tcp, opts.server); !ok) {
      std::cerr << "turntable-sim: --modbus-tcp: " << ok.error() << "\n";
      return 2;
    }
  }
  opts.server.parity = parity[0];
  opts.encoder = !no_encoder;
  opts.faults = {stall, estop, estop_release};
  opts.drop_link_at_s = drop;
  opts.drop_link_for_s = drop_for;

  auto rig = sim::SimRig::Create(opts);
  if (!rig) {
    std::cerr << "turntable-sim: " << rig.error() << "\n";
    return 1;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::printf("turntable-sim: serving %s\n", (*rig)->Describe().c_str());
  std::fflush(stdout);
  (*rig)->Run(g_stop);
  return 0;
}

// turntable-sim: the turntable controller firmware on simulated hardware, served over Modbus.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <iostream>

#include "sim_cli.hpp"
#include "sim_rig.hpp"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace phenorig::fw;
  sim::SimRigOptions opts;
  std::string tcp, parity = "E";
  CLI::App app{"Turntable controller firmware on simulated hardware (motor, home sensor, e-stop, trigger line)"};
  app.add_option("--modbus-tcp", tcp, "Serve Modbus TCP on HOST:PORT (port 0 picks a free one)");
  app.add_option("--modbus-rtu", opts.server.rtu_device, "Serve Modbus RTU on this serial device or pty");
  app.add_option("--baud", opts.server.baud, "RTU baud rate")->capture_default_str();
  app.add_option("--parity", parity, "RTU parity: N, E or O")->check(CLI::IsMember({"N", "E", "O"}))->capture_default_str();
  app.add_option("--stop-bits", opts.server.stop_bits, "RTU stop bits")->check(CLI::Range(1, 2))->capture_default_str();
  app.add_option("--unit-id", opts.server.unit_id, "Modbus unit (slave) id")->check(CLI::Range(1, 247))->capture_default_str();
  sim::AddSimulationOptions(app, opts);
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

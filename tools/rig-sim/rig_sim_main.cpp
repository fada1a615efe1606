// rig-sim: the simulated rig on one machine: turntable firmware (Modbus TCP) and a GigE Vision
// camera on loopback, joined by the trigger line.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <iostream>

#include "rig/rig_file.hpp"
#include "rig_sim.hpp"
#include "test_pattern.hpp"

namespace {
phenorig::rigsim::RigSim* g_rig = nullptr;
void OnSignal(int) {
  if (g_rig != nullptr) g_rig->Stop();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace phenorig;
  std::string rig_path = "rigs/sim.toml", xml = "rigs/sim-camera.xml";
  rigsim::RigSimOptions o;
  CLI::App app{"The simulated rig: turntable firmware on Modbus TCP and a GigE Vision camera on loopback, joined by the "
               "trigger line"};
  app.add_option("--rig", rig_path, "Rig file: the turntable's tcp:// address is where the firmware listens")->capture_default_str();
  app.add_option("--genicam", xml, "GenICam XML of the simulated camera")->capture_default_str();
  app.add_option("--camera-serial", o.camera_serial, "Serial of the simulated camera")->capture_default_str();
  app.add_option("--time-scale", o.turntable.time_scale, "Run the turntable K times faster than real time")->capture_default_str();
  app.footer("Frames show a test pattern carrying the latched table angle until the scene renderer lands.");
  CLI11_PARSE(app, argc, argv);
  try {
    const rig::RigFile rig = rig::LoadRigFile(rig_path);
    auto ep = plc::ParseEndpoint(rig.turntable.connect);
    if (!ep || ep->kind != plc::Endpoint::Kind::kTcp) {
      std::cerr << "rig-sim: " << rig_path << ": turntable.connect must be a tcp:// address for the simulation\n";
      return 2;
    }
    o.turntable.server.tcp_host = ep->host;
    o.turntable.server.tcp_port = ep->port;
    o.turntable.server.unit_id = ep->unit_id;
  } catch (const ConfigError& e) {
    std::cerr << "rig-sim: " << e.what() << "\n";
    return 2;
  }
  o.genicam_xml = xml;
  auto rig = rigsim::RigSim::Start(o, rigsim::DrawTestPattern);
  if (!rig) {
    std::cerr << "rig-sim: " << rig.error().message << "\n";
    return 1;
  }
  g_rig = rig->get();
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::printf("rig-sim: turntable on %s, camera %s\n", (*rig)->turntable_url().c_str(), (*rig)->camera_id().c_str());
  std::fflush(stdout);
  (*rig)->Run();
  return 0;
}

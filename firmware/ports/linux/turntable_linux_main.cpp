// turntable-linux: the controller firmware on a Linux single-board computer.
#include <CLI/CLI.hpp>
#include <toml++/toml.h>

#include <fstream>

#include "toml_guard.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <mutex>
#include <thread>

#include "core/controller.hpp"
#include "climate_sensors.hpp"
#include "gpio_board.hpp"
#include "ports/server/modbus_server.hpp"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

uint64_t MonotonicUs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000ULL + static_cast<uint64_t>(ts.tv_nsec) / 1000;
}

// Reads the board file; returns an error message naming the file and key.
std::string LoadBoard(const std::string& path, phenorig::fw::linux_port::GpioLines& lines,
                      phenorig::fw::ServerOptions& server, phenorig::fw::linux_port::ClimateConfig& climate) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return path + ": cannot open the board file";
  std::string text(phenorig::config::kMaxTomlBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > phenorig::config::kMaxTomlBytes) return path + ": too large for a board file";
  if (const std::string where = phenorig::config::TooDeep(text); !where.empty())
    return path + ":" + where + ": nested too deep for a board file";
  toml::table t;
  try {
    t = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    return path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description());
  }
  auto line = [&](const char* key, unsigned& out) {
    if (auto v = t["gpio"][key].value<int64_t>()) out = static_cast<unsigned>(*v);
  };
  if (auto v = t["gpio"]["chip"].value<std::string>()) lines.chip = *v;
  line("step", lines.step);
  line("direction", lines.direction);
  line("enable", lines.enable);
  line("trigger", lines.trigger);
  line("home", lines.home);
  line("estop", lines.estop);
  if (auto v = t["gpio"]["home_active_low"].value<bool>()) lines.home_active_low = *v;
  if (auto v = t["gpio"]["estop_active_low"].value<bool>()) lines.estop_active_low = *v;
  if (auto v = t["gpio"]["enable_active_low"].value<bool>()) lines.enable_active_low = *v;
  if (auto v = t["modbus"]["tcp"].value<std::string>()) {
    if (auto ok = phenorig::fw::ParseHostPort(*v, server); !ok) return path + ": modbus.tcp: " + ok.error();
  }
  if (auto v = t["modbus"]["rtu"].value<std::string>()) server.rtu_device = *v;
  if (auto v = t["modbus"]["baud"].value<int64_t>()) server.baud = static_cast<int>(*v);
  if (auto v = t["modbus"]["parity"].value<std::string>()) server.parity = v->empty() ? 'E' : (*v)[0];
  if (auto v = t["modbus"]["unit_id"].value<int64_t>()) server.unit_id = static_cast<int>(*v);
  if (auto v = t["climate"]["sensor"].value<std::string>()) climate.sensor = *v;
  if (auto v = t["climate"]["device"].value<std::string>()) climate.device = *v;
  if (auto v = t["climate"]["address"].value<int64_t>()) climate.address = static_cast<int>(*v);
  if (auto v = t["climate"]["period_s"].value<double>()) climate.period_s = *v;
  if (climate.sensor != "none" && climate.sensor != "ds18b20" && climate.sensor != "sht3x")
    return path + ": climate.sensor must be \"none\", \"ds18b20\" or \"sht3x\", not \"" + climate.sensor + "\"";
  if (climate.sensor != "none" && climate.device.empty())
    return path + ": climate.device must name the sensor (/sys/bus/w1/devices/28-... or /dev/i2c-N)";
  if (!(climate.period_s >= 1 && climate.period_s <= 3600)) return path + ": climate.period_s must be 1 to 3600";
  if (server.tcp_host.empty() == server.rtu_device.empty())
    return path + ": [modbus] needs exactly one of tcp = \"HOST:PORT\" and rtu = \"/dev/ttyX\"";
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace phenorig::fw;
  std::string board_file;
  CLI::App app{"Turntable controller firmware on a Linux board: GPIO through libgpiod, Modbus RTU or TCP"};
  app.add_option("--board", board_file, "Board file: [gpio] chip and line offsets, [modbus] rtu or tcp, [climate] the air sensor")->required();
  CLI11_PARSE(app, argc, argv);

  linux_port::GpioLines lines;
  ServerOptions server;
  linux_port::ClimateConfig climate_config;
  if (std::string err = LoadBoard(board_file, lines, server, climate_config); !err.empty()) {
    std::cerr << "turntable-linux: " << err << "\n";
    return 2;
  }
  auto board = linux_port::GpioBoard::Open(lines);
  if (!board) {
    std::cerr << "turntable-linux: " << board.error() << "\n";
    return 1;
  }
  RegisterBank bank;
  std::unique_ptr<linux_port::PolledClimate> climate;
  if (auto reader = linux_port::ClimateReader(climate_config)) climate = std::make_unique<linux_port::PolledClimate>(reader, climate_config.period_s);
  hal::Board hw{**board, (*board)->home(), (*board)->estop(), (*board)->trigger(), nullptr, climate.get()};
  Controller controller(hw, bank);
  auto modbus = ModbusServer::Open(server, bank, controller, MonotonicUs);
  if (!modbus) {
    std::cerr << "turntable-linux: " << modbus.error() << "\n";
    return 1;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::printf("turntable-linux: serving %s on %s\n", (*modbus)->Describe().c_str(), lines.chip.c_str());
  std::fflush(stdout);

  // Modbus in its own thread, so a slow frame never holds up the step train; the lock keeps a
  // request and a control tick from touching the controller at once.
  std::mutex lock;
  (*modbus)->SetLock(&lock);
  std::thread serving([&] {
    while (!g_stop) (*modbus)->Poll(100'000);
  });
  // A fixed-rate loop on absolute deadlines so the control period does not drift with load.
  timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  const long period_ns = static_cast<long>(controller.period_us()) * 1000;
  while (!g_stop) {
    {
      std::lock_guard<std::mutex> guard(lock);
      controller.Tick(MonotonicUs());
    }
    next.tv_nsec += period_ns;
    if (next.tv_nsec >= 1'000'000'000L) next.tv_nsec -= 1'000'000'000L, ++next.tv_sec;
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
  serving.join();
  return 0;
}

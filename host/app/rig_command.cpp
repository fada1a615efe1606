#include "rig_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "daemon_client.hpp"

namespace phenorig::app {

namespace {

using nlohmann::json;

struct RigArgs {
  std::string url;
  bool json_out = false;
};

// One line for the controller: its state, angle and homing, and a latched fault with what to do.
std::string ControllerLine(const json& c) {
  if (!c.value("reachable", false)) return "controller unreachable: " + c.value("error", std::string("no answer"));
  std::string line = "controller " + c.value("state", std::string("?"));
  if (c.contains("angle_deg")) {
    char angle[64];
    std::snprintf(angle, sizeof angle, ", %.2f deg, %s", c["angle_deg"].get<double>(), c.value("homed", false) ? "homed" : "not homed");
    line += angle;
  }
  if (!c.value("fault", std::string()).empty()) line += "; fault: " + c["fault"].get<std::string>() + " (" + c.value("fault_action", std::string()) + ")";
  return line;
}

int Run(const RigArgs& a, const char* command, const std::string& method, const std::string& path) {
  const DaemonReply r = CallDaemon(a.url, method, path, method == "POST" ? "{}" : "", "application/json", 660);
  if (!r.error.empty()) {
    std::cerr << "phenorig rig " << command << ": " << r.error << "\n";
    return 1;
  }
  if (a.json_out) {
    std::cout << r.body << "\n";
    return 0;
  }
  const json j = json::parse(r.body);
  std::printf("%s\n", ControllerLine(j["controller"]).c_str());
  if (j.contains("camera")) {
    const json& cam = j["camera"];
    if (cam.value("present", false))
      std::printf("camera %s %s (%s, %s)\n", cam.value("vendor", std::string()).c_str(), cam.value("model", std::string()).c_str(),
                  cam.value("driver", std::string()).c_str(), cam.value("id", std::string()).c_str());
    else
      std::printf("camera absent: %s\n", cam.value("error", std::string("not found")).c_str());
  }
  if (j.contains("busy")) std::printf("busy: %s\n", j["busy"].get<std::string>().c_str());
  return 0;
}

}  // namespace

void AddRigCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<RigArgs>();
  CLI::App* rig = app.add_subcommand("rig", "The rig's controller and camera between scans (through phenorigd)");
  rig->require_subcommand(1);
  rig->add_option("--url", a->url, "phenorigd's address (default: PHENORIG_URL, else http://127.0.0.1:8750)");
  rig->add_flag("--json", a->json_out, "Print phenorigd's JSON reply");
  CLI::App* status = rig->add_subcommand("status", "The controller's state, its faults and what to do about them, and the camera");
  CLI::App* home = rig->add_subcommand("home", "Home the table (waits until it rests at zero)");
  CLI::App* clear = rig->add_subcommand("clear-fault", "Clear the controller's latched faults (release the e-stop first)");
  status->callback([a, exit_code] { *exit_code = Run(*a, "status", "GET", "/api/rig"); });
  home->callback([a, exit_code] { *exit_code = Run(*a, "home", "POST", "/api/rig/home"); });
  clear->callback([a, exit_code] { *exit_code = Run(*a, "clear-fault", "POST", "/api/rig/clear-fault"); });
}

}  // namespace phenorig::app

// phenorigd: the rig's daemon. Runs scans on the rig, reconstruction and trait jobs after them,
// and serves the HTTP API on loopback (a bearer token is required on any other address).
// Logs one line per event to stderr (journald keeps them under systemd, with "<N>" priorities);
// tells systemd it is ready (Type=notify); SIGTERM or SIGINT stop it cleanly: the current turn
// is cancelled with its frames kept, the running job is ended with its processes and runs again
// at the next start.
// The daemon's headers (Eigen among them) before httplib's <resolv.h> and its `_res` macro.
#include "choice_option.hpp"
#include "daemon/barcode_reader.hpp"
#include "daemon/http_api.hpp"
#include "daemon/rig_service.hpp"
#include "sched/schedule.hpp"
#include "store/plant_fields.hpp"
#include "util/clock.hpp"
// httplib (through guarded_server.hpp) last: its <resolv.h> defines a `_res` macro.
#include "daemon/guarded_server.hpp"

#include <CLI/CLI.hpp>
#include <httplib.h>
#include <systemd/sd-daemon.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

namespace {

// The dashboard's folder: the one named, else web/ beside the bin/ this program is in (a build
// tree), else the installed one; "" when none holds an index.html.
std::string WebFolder(const std::string& named, const char* argv0) {
  namespace fs = std::filesystem;
  if (!named.empty()) return named;
  std::error_code ec;
  const fs::path self = fs::canonical("/proc/self/exe", ec);
  const fs::path beside = (ec ? fs::absolute(argv0, ec) : self).parent_path().parent_path() / "web";
  for (const fs::path& dir : {beside, fs::path("/usr/share/phenorig/web")})
    if (fs::exists(dir / "index.html", ec)) return dir.string();
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace phenorig;
  std::string rig_path, data_dir = "phenorig-data", listen = "127.0.0.1:8750", token_file, web_dir;
  daemon::ServiceOptions options;
  CLI::App app{"phenorigd: the rig's daemon (scans, reconstruction and trait jobs, the HTTP API)"};
  app.add_option("--rig", rig_path, "Rig file")->required();
  app.add_option("--data", data_dir, "Data folder: database.sqlite and scans/")->capture_default_str();
  app.add_option("--listen", listen, "HOST:PORT to serve the API on")->capture_default_str();
  app.add_option("--web", web_dir, "The dashboard's built files, served at / (default: ../web beside this program, else /usr/share/phenorig/web)");
  app.add_option("--token-file", token_file, "File holding the bearer token (required unless bound to loopback)");
  app.add_option("--camera", options.camera_id, "Camera id (default: the rig file's)");
  app::AddChoiceOption(&app, "--sparse", options.recon.sparse, recon::kSparseStageNames, "COLMAP's sparse stage in jobs");
  std::string barcode_device;
  app.add_option("--barcode-device", barcode_device,
                 "Barcode reader: serial (e.g. /dev/ttyACM0) or keyboard wedge (/dev/input/by-id/...-event-kbd); "
                 "each code read serves that plant's waiting scan, or starts one");
  std::string barcode_kind = "auto";
  app.add_option("--barcode-kind", barcode_kind, "auto (keyboard under /dev/input/, else serial), serial, or keyboard")
      ->check(CLI::IsMember({"auto", "serial", "keyboard"}))
      ->capture_default_str();
  app.add_option("--schedule-tick-s", options.schedule_tick_s, "How often schedules are checked for due slots (seconds on the daemon's clock)")
      ->capture_default_str();
  app.add_option("--missed-after-s", options.missed_after_s,
                 "A scheduled scan not started this long after its slot is reported missed (seconds on the daemon's clock)")
      ->capture_default_str();
  std::string clock_start;
  double clock_scale = 1, clock_origin = 0;
  app.add_option("--clock-start", clock_start,
                 "For a simulated season: the time (UTC, ISO 8601) the daemon's clock reads at --clock-origin; scans, "
                 "schedules, climate samples and thermal time all follow this clock");
  app.add_option("--clock-scale", clock_scale, "... how many times as fast as the wall clock it runs")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 1e7));
  app.add_option("--clock-origin", clock_origin, "... and the real Unix time (seconds) at which it reads --clock-start (default: now)");
  CLI11_PARSE(app, argc, argv);
  if (!clock_start.empty()) {
    const auto start = sched::ParseUtcIso(clock_start);
    if (!start) {
      std::cerr << "phenorigd: --clock-start must be a UTC time such as 2026-05-01T00:00:00Z, not '" << clock_start << "'\n";
      return 2;
    }
    const double now = WallSeconds();
    SetScaledClock(static_cast<double>(*start), clock_scale, clock_origin > 0 ? clock_origin : now);
    std::cerr << "phenorigd: the clock reads " << clock_start << " at " << std::fixed << (clock_origin > 0 ? clock_origin : now)
              << " and runs " << clock_scale << " times as fast as the wall clock\n";
  } else if (clock_scale != 1 || clock_origin != 0) {
    std::cerr << "phenorigd: --clock-scale and --clock-origin need --clock-start\n";
    return 2;
  }

  const auto colon = listen.rfind(':');
  if (colon == std::string::npos) {
    std::cerr << "phenorigd: --listen must be HOST:PORT, not '" << listen << "'\n";
    return 2;
  }
  const std::string host = listen.substr(0, colon);
  int port = 0;
  try {
    port = std::stoi(listen.substr(colon + 1));
  } catch (const std::exception&) {
    std::cerr << "phenorigd: --listen: bad port in '" << listen << "'\n";
    return 2;
  }
  std::string token;
  if (const char* env = std::getenv("PHENORIG_TOKEN")) token = env;
  if (!token_file.empty()) {
    std::ifstream in(token_file);
    if (!(in >> token)) {
      std::cerr << "phenorigd: " << token_file << ": cannot read a token\n";
      return 2;
    }
  }
  const bool loopback = host == "127.0.0.1" || host == "localhost" || host == "::1";
  if (!loopback && token.empty()) {
    std::cerr << "phenorigd: listening on " << host << " needs a bearer token (--token-file or PHENORIG_TOKEN)\n";
    return 2;
  }
  if (auto rig = rig::ReadRigFile(rig_path)) {
    options.rig = std::move(*rig);
  } else {
    std::cerr << "phenorigd: " << rig.error().message << "\n";
    return 2;
  }
  options.data_dir = data_dir;
  recon::UseReference(options.rig.reference, options.recon);
  // Jobs run the phenorig that sits beside this phenorigd.
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  options.phenorig = ((ec ? std::filesystem::path(argv[0]) : self).parent_path() / "phenorig").string();

  // Signals are taken by a thread of their own (sigwait), so no handler runs inside a scan.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto service = daemon::RigService::Start(options);
  if (!service) {
    std::cerr << "<3>phenorigd: " << service.error().message << "\n";
    return 1;
  }
  (*service)->Subscribe([](const nlohmann::json& e) { std::cerr << "<6>" << e.dump() << "\n"; });
  std::unique_ptr<daemon::BarcodeReader> barcode;
  if (!barcode_device.empty()) {
    auto* svc = service->get();
    auto reader = daemon::BarcodeReader::Start(
        barcode_device, *daemon::ParseReaderKind(barcode_kind),
        [svc](const std::string& code) {
          auto id = svc->PlantPlaced(code);
          if (id) std::cerr << "<6>phenorigd: barcode " << code << ": scan " << *id << " queued\n";
          else std::cerr << "<4>phenorigd: barcode " << code << ": " << id.error().message << "\n";
        },
        [](const std::string& problem) { std::cerr << "<4>phenorigd: " << problem << "\n"; });
    if (!reader) {
      std::cerr << "<3>phenorigd: " << reader.error().message << "\n";
      return 1;
    }
    barcode = std::move(*reader);
  }
  // Requests reach its workers only once their headers have arrived, so slow or idle clients
  // cannot hold them (daemon/guarded_server.hpp); each /api/events subscriber holds one.
  daemon::GuardedServer server;
  server.set_payload_max_length(store::kMaxImportBytes + (1 << 20));  // httplib answers 413 beyond it
  daemon::InstallRoutes(server, **service, token, WebFolder(web_dir, argv[0]));
  if (!server.Bind(host, port)) {
    std::cerr << "<3>phenorigd: cannot listen on " << listen << " (in use, or not this machine's address)\n";
    return 1;
  }
  std::thread signal_thread([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    std::cerr << "<5>phenorigd: " << (sig == SIGTERM ? "SIGTERM" : "SIGINT") << ": stopping\n";
    sd_notify(0, "STOPPING=1");
    server.Stop();
  });
  std::cerr << "<6>phenorigd: serving http://" << listen << "/api/ for rig " << options.rig.name << ", data in " << data_dir
            << "\n";
  sd_notify(0, "READY=1");
  server.Serve();
  signal_thread.join();
  barcode.reset();
  (*service)->Shutdown();
  std::cerr << "<6>phenorigd: stopped\n";
  return 0;
}

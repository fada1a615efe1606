#include "turntable_command.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "plc/status_json.hpp"
#include "plc/turntable_client.hpp"
#include "rig/rig_file.hpp"

namespace phenorig::app {

namespace {

struct TurntableArgs {
  std::string connect;
  std::string rig;
  bool json = false;
  double rpm = 0;  // 0: the rig file's (or the default 1.2)
  int turns = 1;
  int triggers = 36;
  double offset_deg = 0;
  std::vector<double> angles;
  double angle_deg = 0;
  double by_deg = 0;
  bool negative = false;
  int timeout_s = 0;
};

// One line on stderr that rewrites itself on a terminal and prints every tenth of the way elsewhere.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), tty_(isatty(STDERR_FILENO)) {}
  void Show(const plc::TurntableStatus& s, double fraction) {
    if (!enabled_) return;
    char line[160];
    std::snprintf(line, sizeof line, "%-8s %7.2f deg  %5.2f rpm  %u/%u pulses  %3.0f%%", plc::StateName(s.state),
                  s.angle_deg, s.speed_rpm, s.trigger_count, s.triggers_planned, 100 * fraction);
    if (tty_) {
      std::fprintf(stderr, "\r%s", line);
    } else if (fraction >= next_) {
      std::fprintf(stderr, "%s\n", line);
      while (next_ <= fraction) next_ += 0.1;
    }
  }
  void Done() {
    if (enabled_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  bool tty_;
  double next_ = 0;
};

int Report(const Error& e) {
  std::cerr << "phenorig turntable: " << e.message << "\n";
  return e.code == ErrorCode::kInvalidArgument ? 2 : 1;
}

using plc::StatusJson;

struct Session {
  std::unique_ptr<plc::TurntableClient> client;
  double rpm = 1.2;
};

Result<Session> Open(const TurntableArgs& a) {
  plc::ClientOptions opts;
  Session session;
  int watchdog_ms = 0;
  if (!a.rig.empty()) {
    auto loaded = rig::ReadRigFile(a.rig);
    if (!loaded) return tl::unexpected(loaded.error());
    const rig::RigFile& rig = *loaded;
    auto from_rig = rig::TurntableClientOptions(rig);
    if (!from_rig) return tl::unexpected(from_rig.error());
    opts = *from_rig;
    session.rpm = rig.turntable.rpm;
    watchdog_ms = rig.turntable.watchdog_ms;
  }
  if (!a.connect.empty()) {
    auto ep = plc::ParseEndpoint(a.connect);
    if (!ep) return tl::unexpected(ep.error());
    opts.endpoint = *ep;
  }
  if (a.rig.empty() && a.connect.empty())
    return Fail(ErrorCode::kInvalidArgument, "say which turntable: --connect tcp://HOST:PORT, --connect rtu:///dev/ttyX or --rig FILE");
  if (a.rpm > 0) session.rpm = a.rpm;
  auto client = plc::TurntableClient::Connect(opts);
  if (!client) return tl::unexpected(client.error());
  session.client = std::move(*client);
  if (!a.rig.empty() && opts.profile.identify) {
    // The rig file's watchdog, so the table stops by itself if this host goes away mid-turn.
    if (auto ok = session.client->SetWatchdog(static_cast<uint16_t>(watchdog_ms)); !ok) return tl::unexpected(ok.error());
  }
  return session;
}

// Waits for the motion just started, with progress; collects pulses when asked to.
Result<plc::TurntableStatus> Follow(plc::TurntableClient& c, const TurntableArgs& a, double expected_s,
                                    std::vector<plc::TriggerPulse>* pulses, double total_deg) {
  Progress progress(true);  // stderr, so it never mixes with --json on stdout
  double travelled = 0;
  double last_angle = -1;
  plc::WaitCallbacks cb;
  cb.on_status = [&](const plc::TurntableStatus& s) {
    if (last_angle >= 0) {
      double d = std::fabs(s.angle_deg - last_angle);
      if (d > 180) d = 360 - d;
      travelled += d;
    }
    last_angle = s.angle_deg;
    progress.Show(s, total_deg > 0 ? std::min(1.0, travelled / total_deg) : 0);
  };
  if (pulses != nullptr) cb.on_pulse = [&](const plc::TriggerPulse& p) { pulses->push_back(p); };
  const int timeout_s = a.timeout_s > 0 ? a.timeout_s : static_cast<int>(expected_s * 2 + 30);
  auto done = c.WaitUntilIdle(std::chrono::seconds(timeout_s), cb);
  progress.Done();
  return done;
}

int RunStatus(const TurntableArgs& a) {
  auto s = Open(a);
  if (!s) return Report(s.error());
  auto st = s->client->ReadStatus();
  if (!st) return Report(st.error());
  if (a.json) {
    nlohmann::json j = StatusJson(*st);
    const auto& id = s->client->identity();
    j["map_version"] = id.map_version;
    j["firmware"] = std::to_string(id.firmware_major) + "." + std::to_string(id.firmware_minor);
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("turntable %s: %s%s%s, %s, angle %.2f deg, speed %.3f rpm, %u steps/rev, %u pulses\n",
              s->client->url().c_str(), plc::StateName(st->state), st->fault != Fault::kNone ? " (" : "",
              st->fault != Fault::kNone ? (std::string(plc::FaultName(st->fault)) + ")").c_str() : "",
              st->homed() ? "homed" : "not homed", st->angle_deg, st->speed_rpm, st->steps_per_rev, st->trigger_count);
  return 0;
}

int RunHome(const TurntableArgs& a) {
  auto s = Open(a);
  if (!s) return Report(s.error());
  if (auto ok = s->client->Home(); !ok) return Report(ok.error());
  auto st = Follow(*s->client, a, 200, nullptr, 0);
  if (!st) return Report(st.error());
  if (a.json) std::cout << StatusJson(*st).dump(2) << "\n";
  else std::printf("homed: zero set at the home sensor\n");
  return 0;
}

int RunRotate(const TurntableArgs& a) {
  auto s = Open(a);
  if (!s) return Report(s.error());
  plc::RotationPlan plan;
  plan.rpm = s->rpm;
  plan.turns = static_cast<uint16_t>(a.turns);
  plan.triggers_per_turn = static_cast<uint16_t>(a.angles.empty() ? a.triggers : 0);
  plan.angles_deg = a.angles;
  plan.offset_deg = a.offset_deg;
  plan.negative = a.negative;
  if (auto ok = s->client->StartRotation(plan); !ok) return Report(ok.error());
  std::vector<plc::TriggerPulse> pulses;
  const double expected_s = 60.0 * a.turns / plan.rpm;
  auto st = Follow(*s->client, a, expected_s, &pulses, 360.0 * a.turns);
  if (!st) return Report(st.error());
  const uint64_t t0 = pulses.empty() ? 0 : pulses.front().time_us;
  if (a.json) {
    nlohmann::json out = {{"turns", a.turns}, {"rpm", plan.rpm}, {"final", StatusJson(*st)}};
    nlohmann::json list = nlohmann::json::array();
    for (const auto& p : pulses)
      list.push_back({{"index", p.index},
                      {"angle_deg", p.angle_deg},
                      {"time_s", (p.time_us - t0) / 1e6},
                      {"position_steps", p.position_steps},
                      {"controller_time_us", p.time_us}});
    out["triggers"] = list;
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("%-6s %10s %10s %14s\n", "pulse", "angle_deg", "time_s", "position_steps");
  for (const auto& p : pulses)
    std::printf("%-6u %10.3f %10.3f %14d\n", p.index, p.angle_deg, (p.time_us - t0) / 1e6, p.position_steps);
  std::printf("%zu pulses in %d turn(s) at %.2f rpm; the table is %s at %.2f deg\n", pulses.size(), a.turns, plan.rpm,
              plc::StateName(st->state), st->angle_deg);
  return 0;
}

int RunMove(const TurntableArgs& a, bool absolute) {
  auto s = Open(a);
  if (!s) return Report(s.error());
  auto ok = absolute ? s->client->Goto(a.angle_deg, a.negative, s->rpm) : s->client->MoveBy(a.by_deg, s->rpm);
  if (!ok) return Report(ok.error());
  auto st = Follow(*s->client, a, 60.0 / s->rpm * (absolute ? 1 : std::fabs(a.by_deg) / 360 + 1), nullptr, 0);
  if (!st) return Report(st.error());
  if (a.json) std::cout << StatusJson(*st).dump(2) << "\n";
  else std::printf("at %.2f deg\n", st->angle_deg);
  return 0;
}

int RunSimple(const TurntableArgs& a, Result<void> (plc::TurntableClient::*action)(), const char* done) {
  auto s = Open(a);
  if (!s) return Report(s.error());
  if (auto ok = ((*s->client).*action)(); !ok) return Report(ok.error());
  std::printf("%s\n", done);
  return 0;
}

}  // namespace

void AddTurntableCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<TurntableArgs>();
  CLI::App* tt = app.add_subcommand("turntable", "Drive the turntable controller (our firmware or a PLC) over Modbus");
  tt->require_subcommand(1);
  auto common = [args](CLI::App* c) {
    c->add_option("--connect", args->connect, "tcp://HOST:PORT or rtu:///dev/ttyX?baud=19200&parity=E[&unit=N]");
    c->add_option("--rig", args->rig, "Rig file (rigs/*.toml): its [turntable] section");
    c->add_flag("--json", args->json, "Print one JSON object instead of text");
    c->add_option("--timeout-s", args->timeout_s, "Give up waiting for the motion after this long");
  };
  CLI::App* status = tt->add_subcommand("status", "Print the controller's state, angle, speed and faults");
  CLI::App* home = tt->add_subcommand("home", "Seek the home sensor, back off, approach slowly and set zero there");
  CLI::App* rotate = tt->add_subcommand("rotate", "Turn N times, firing the camera trigger at planned angles; prints each pulse");
  CLI::App* go = tt->add_subcommand("goto", "Move to an absolute table angle (needs homing)");
  CLI::App* move = tt->add_subcommand("move", "Move by a relative angle");
  CLI::App* stop = tt->add_subcommand("stop", "Ramped stop");
  CLI::App* estop = tt->add_subcommand("estop", "Emergency stop: immediate, latches a fault");
  CLI::App* clear = tt->add_subcommand("clear", "Clear latched faults (the e-stop must be released)");
  for (CLI::App* c : {status, home, rotate, go, move, stop, estop, clear}) common(c);
  for (CLI::App* c : {rotate, go, move}) {
    c->add_option("--rpm", args->rpm, "Table speed, 0.1 to 3.0 rpm (default: the rig file's, else 1.2)");
    c->add_flag("--negative", args->negative, "Turn in the negative direction");
  }
  rotate->add_option("--turns", args->turns, "Whole turns")->check(CLI::Range(1, 1000))->capture_default_str();
  rotate->add_option("--triggers", args->triggers, "Evenly spaced trigger pulses per turn (0: none)")
      ->check(CLI::Range(0, 720))->capture_default_str();
  rotate->add_option("--offset-deg", args->offset_deg, "Angle of the first pulse after the start")->capture_default_str();
  rotate->add_option("--angles", args->angles, "Explicit trigger angles in degrees from the start (instead of --triggers)");
  go->add_option("angle_deg", args->angle_deg, "Target angle in degrees")->required();
  move->add_option("by_deg", args->by_deg, "Relative angle in degrees (negative turns back)")->required();

  status->callback([args, exit_code] { *exit_code = RunStatus(*args); });
  home->callback([args, exit_code] { *exit_code = RunHome(*args); });
  rotate->callback([args, exit_code] { *exit_code = RunRotate(*args); });
  go->callback([args, exit_code] { *exit_code = RunMove(*args, true); });
  move->callback([args, exit_code] { *exit_code = RunMove(*args, false); });
  stop->callback([args, exit_code] { *exit_code = RunSimple(*args, &plc::TurntableClient::Stop, "stopping"); });
  estop->callback([args, exit_code] { *exit_code = RunSimple(*args, &plc::TurntableClient::EmergencyStop, "e-stop latched"); });
  clear->callback([args, exit_code] { *exit_code = RunSimple(*args, &plc::TurntableClient::ClearFaults, "faults cleared"); });
}

}  // namespace phenorig::app

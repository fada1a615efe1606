#include "acquire_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "imaging_commands.hpp"
#include "acquire/rig_devices.hpp"
#include "acquire/scan_writer.hpp"
#include "acquire/turn_acquisition.hpp"

namespace phenorig::app {
namespace {

struct AcquireArgs {
  std::string rig, out, camera, plant = "unnamed", stage = "V3";
  int images = 0;  // 0: the rig's count for the stage
  double rpm = 0;  // 0: the rig's
  bool no_reshoot = false;
};

int Fail(const std::string& message) {
  std::cerr << "phenorig acquire: " << message << "\n";
  return 1;
}

int Run(const AcquireArgs& a) {
  const rig::RigFile rig = rig::LoadRigFile(a.rig);
  acquire::TurnOptions turn;
  turn.images = a.images > 0 ? a.images : rig.acquisition.ImagesFor(a.stage);
  turn.rpm = a.rpm > 0 ? a.rpm : rig.turntable.rpm;
  turn.settle_s = rig.acquisition.settle_s;
  turn.reshoot_missing = !a.no_reshoot;
  turn.shot = acquire::ShotFor(rig);

  auto table = acquire::ConnectTurntable(rig);
  if (!table) return Fail("turntable: " + table.error().message);
  auto cam = acquire::OpenRigCamera(rig, a.camera, acquire::CameraTriggerFor(rig));
  if (!cam) return Fail("camera: " + cam.error().message);
  auto status = (*table)->ReadStatus();
  if (!status) return Fail("turntable: " + status.error().message);
  if (!status->homed()) {
    std::fprintf(stderr, "homing the turntable...\n");
    if (auto ok = (*table)->Home(); !ok) return Fail("homing: " + ok.error().message);
    if (auto ok = (*table)->WaitUntilIdle(std::chrono::seconds(300), {}); !ok) return Fail("homing: " + ok.error().message);
  }
  if (auto ok = (*cam)->Start(); !ok) return Fail("camera: " + ok.error().message);
  acquire::ScanInfo info{a.plant, a.stage, store::UtcNowIso(), (*cam)->Info()};
  std::fprintf(stderr, "scanning %s (%s): %d frames at %.2f rpm\n", a.plant.c_str(), a.stage.c_str(), turn.images, turn.rpm);
  int last_reported = -1;
  auto report = [&](const acquire::TurnProgress& p) {
    if (p.frames == last_reported && p.stage == "turning") return;
    last_reported = p.frames;
    std::fprintf(stderr, "  %s: %d/%d frames, table at %.1f deg\n", p.stage.c_str(), p.frames, p.planned, p.angle_deg);
  };
  auto result = acquire::StopAndShoot(rig) ? acquire::AcquireStopAndShoot(**cam, **table, turn, report)
                                           : acquire::AcquireTurn(**cam, **table, turn, report);
  (void)(*cam)->Stop();
  if (!result) return Fail(result.error().message);
  if (auto ok = acquire::WriteScanFolder(a.out, *result, info, rig, turn.images); !ok) return Fail(ok.error().message);
  std::printf("%s: %zu of %d frames (%d re-shot, %d extra dropped), turn %.1f s, worst pairing residual %.1f ms\n",
              a.out.c_str(), result->frames.size(), turn.images, result->reshot, result->extra_frames, result->turn_s,
              result->worst_residual_s * 1e3);
  if (!result->failure.empty()) return Fail("the turn ended early: " + result->failure + " (frames taken are kept in " + a.out + ")");
  if (!result->missing.empty()) return Fail(std::to_string(result->missing.size()) + " planned frames are missing");
  return 0;
}

}  // namespace

void AddAcquireCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<AcquireArgs>();
  CLI::App* c = app.add_subcommand("acquire", std::string(ImagingCommandDescription("acquire")));
  c->add_option("--rig", a->rig, "Rig file")->required();
  c->add_option("--out", a->out, "Scan folder to write (images/ and scan.json)")->required();
  c->add_option("--plant", a->plant, "Plant id recorded with the scan")->capture_default_str();
  c->add_option("--stage", a->stage, "Growth stage (V.. or R..): picks the rig's images per turn")->capture_default_str();
  c->add_option("--images", a->images, "Frames per turn (default: the rig's for the stage)");
  c->add_option("--rpm", a->rpm, "Table speed (default: the rig's)");
  c->add_option("--camera", a->camera, "Camera id (default: the rig's, else the first found)");
  c->add_flag("--no-reshoot", a->no_reshoot, "Do not stop-and-shoot angles whose frame went missing");
  c->callback([a, exit_code] { *exit_code = Run(*a); });
}

}  // namespace phenorig::app

#include "acquire_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "imaging_commands.hpp"
#include "acquire/scan_sequence.hpp"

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
  auto loaded = rig::ReadRigFile(a.rig);
  if (!loaded) {
    std::cerr << "phenorig acquire: " << loaded.error().message << "\n";
    return 2;
  }
  const rig::RigFile& rig = *loaded;
  acquire::ScanRequest request;
  request.folder = a.out;
  request.plant_id = a.plant;
  request.stage = a.stage;
  request.camera_id = a.camera;
  request.images = a.images;
  request.rpm = a.rpm;
  request.reshoot_missing = !a.no_reshoot;
  request.on_note = [](const std::string& what) { std::fprintf(stderr, "%s\n", what.c_str()); };
  request.on_step = [&](acquire::ScanStep step, int) {
    if (step == acquire::ScanStep::kAcquiring)
      std::fprintf(stderr, "scanning %s (%s): %d frames at %.2f rpm\n", a.plant.c_str(), a.stage.c_str(),
                   a.images > 0 ? a.images : rig.acquisition.ImagesFor(a.stage), a.rpm > 0 ? a.rpm : rig.turntable.rpm);
  };
  int last_reported = -1;
  request.on_progress = [&](const acquire::TurnProgress& p) {
    if (p.frames == last_reported && p.stage == "turning") return;
    last_reported = p.frames;
    std::fprintf(stderr, "  %s: %d/%d frames, table at %.1f deg\n", p.stage.c_str(), p.frames, p.planned, p.angle_deg);
  };
  const acquire::ScanOutcome outcome = acquire::RunScan(rig, request);
  const acquire::TurnResult& turn = outcome.turn;
  if (!turn.frames.empty() || outcome.state == acquire::ScanOutcome::State::kStored)
    std::printf("%s: %zu of %d frames (%d re-shot, %d extra dropped), turn %.1f s, worst pairing residual %.1f ms\n",
                a.out.c_str(), turn.frames.size(), outcome.images_planned, turn.reshot, turn.extra_frames, turn.turn_s,
                turn.worst_residual_s * 1e3);
  if (outcome.state != acquire::ScanOutcome::State::kStored) return Fail(outcome.reason);
  if (!turn.missing.empty()) return Fail(std::to_string(turn.missing.size()) + " planned frames are missing");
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

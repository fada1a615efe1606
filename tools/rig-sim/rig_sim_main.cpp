// rig-sim: the simulated rig on one machine: turntable firmware (Modbus TCP) and a GigE Vision
// camera on loopback, joined by the trigger line; the camera shows a synthetic plant.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "board_scene.hpp"
#include "growing_scene.hpp"
#include "plant-synth/ground_truth.hpp"
#include "plant-synth/growth_options.hpp"
#include "plant_scene.hpp"
#include "ports/sim/sim_cli.hpp"
#include "rig/rig_file.hpp"
#include "rig_sim.hpp"
#include "test_pattern.hpp"
#include "view_set.hpp"

namespace {
phenorig::rigsim::RigSim* g_rig = nullptr;
void OnSignal(int) {
  if (g_rig != nullptr) g_rig->Stop();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace phenorig;
  std::string rig_path = "rigs/sim.toml", xml = "rigs/sim-camera.xml", truth_path, truth_dir;
  rigsim::RigSimOptions o;
  synth::PlantSpec spec;
  rigsim::RenderOptions render;
  bool test_pattern = false;
  CLI::App app{"The simulated rig: turntable firmware on Modbus TCP and a GigE Vision camera on loopback, joined by the "
               "trigger line; the camera renders a synthetic plant on the turning table"};
  app.add_option("--rig", rig_path, "Rig file: the turntable's tcp:// address, the camera's intrinsics and placement")
      ->capture_default_str();
  app.add_option("--genicam", xml, "GenICam XML of the simulated camera")->capture_default_str();
  app.add_option("--camera-serial", o.camera_serial, "Serial of the simulated camera")->capture_default_str();
  app.add_option("--plant", spec.species, "soybean, cotton, wheat or brassica")->capture_default_str();
  app.add_option("--stage", spec.stage, "Growth stage: V1.., or R1..R6 for soybean and brassica")->capture_default_str();
  app.add_option("--seed", spec.seed, "Seed of the plant's random choices")->capture_default_str();
  app.add_option("--ground-truth", truth_path, "Write the plant's ground_truth.json here");
  synth::AddGrowthLawOptions(app, spec.growth);
  bool grow = false;
  rigsim::GrowingOptions growing;
  app.add_flag("--grow", grow,
               "A season on the table: before each turn the plant is grown along the law to the thermal time the air has given "
               "it since sowing (t = 0 of --climate-origin-unix)");
  app.add_option("--base-c", growing.base_c, "With --grow: the species' base temperature")->capture_default_str();
  app.add_option("--season-truth", growing.truth_path, "With --grow: append each turn's truth here (JSON lines)");
  app.add_option("--truth-dir", truth_dir, "Write each frame's label mask and true pose into this folder");
  app.add_flag("--test-pattern", test_pattern, "Show the angle-carrying test pattern instead of the plant");
  std::string board_text;
  app.add_option("--board", board_text,
                 "Show a calibration chessboard lying on the table instead of the plant: COLSxROWS:SQUARE_MM (inner "
                 "corners), e.g. 9x6:20, for `phenorig calibrate`");
  rigsim::BoardSpec board;
  app.add_option("--board-height-m", board.board.height_m, "With --board: its face's height above the pot rim")->capture_default_str();
  app.add_option("--noise", render.noise_sigma, "Sensor noise, grey levels (standard deviation)")->capture_default_str();
  app.add_option("--vignetting", render.vignetting, "Darkening at the image corners, 0-1")->capture_default_str();
  app.add_option("--exposure-gain", render.exposure_gain, "Image brightness relative to the set exposure")->capture_default_str();
  app.add_option("--exposure-jitter", render.exposure_jitter, "Each frame's brightness varies by up to this fraction")
      ->capture_default_str();
  app.add_option("--blur-px", render.blur_px, "Defocus blur, Gaussian sigma in pixels")->capture_default_str();
  std::vector<int> backdrop;
  app.add_option("--backdrop-rgb", backdrop, "Backdrop colour R,G,B (default 70,80,120; e.g. 18,18,22 for a dark one)")
      ->delimiter(',')
      ->expected(3)
      ->check(CLI::Range(0, 255));
  std::string views_dir;
  rigsim::ViewSetOptions views;
  app.add_option("--render-views", views_dir,
                 "Instead of running the rig: photograph the plant from around it into DIR/images/ with the cameras' "
                 "centres in DIR/positions.txt (for `phenorig recon --images DIR/images --poses DIR/positions.txt`), then exit");
  app.add_option("--views", views.views, "With --render-views: how many")->capture_default_str()->check(CLI::Range(3, 1000));
  app.add_option("--view-elevations", views.elevations_deg, "With --render-views: rings at these elevations, degrees (default: the rig's)")
      ->delimiter(',');
  app.add_option("--positions-noise-mm", [&views](const CLI::results_t& r) { views.positions_noise_m = std::stod(r[0]) / 1000; return true; },
                 "With --render-views: each written camera centre off by this much per axis (Gaussian), as measured by hand");
  app.add_option("--view-format", views.format, "With --render-views: png or jpg")->check(CLI::IsMember({"png", "jpg"}))->capture_default_str();
  bool no_reference = false;
  app.add_flag("--no-reference", no_reference, "Leave the reference sphere out of the scene");
  app.add_option("--drop-pulse", o.drop_pulses, "Fault: the camera misses this trigger pulse (1 = first; repeatable)");
  app.add_option("--frame-delay-s", o.frame_delay_s, "Fault: every frame leaves the camera this late");
  app.add_option("--disconnect-at-pulse", o.disconnect_at_pulse, "Fault: the camera leaves the network at this pulse");
  fw::sim::AddSimulationOptions(app, o.turntable);
  CLI11_PARSE(app, argc, argv);

  rig::RigFile rig;
  try {
    rig = rig::LoadRigFile(rig_path);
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
  if (backdrop.size() == 3)
    render.backdrop_rgb = {static_cast<uint8_t>(backdrop[0]), static_cast<uint8_t>(backdrop[1]), static_cast<uint8_t>(backdrop[2])};
  spec.reference_diameter_m = rig.reference.size_m;
  for (int c = 0; c < 3; ++c) spec.reference_rgb[c] = static_cast<uint8_t>(rig.reference.colour_rgb[c]);
  spec.reference = !no_reference;

  std::unique_ptr<rigsim::PlantScene> scene;
  std::unique_ptr<rigsim::BoardScene> board_scene;
  std::unique_ptr<rigsim::GrowingScene> growing_scene;
  rigsim::FrameFill hook = rigsim::DrawTestPattern;
  if (!board_text.empty()) {
    if (!rig::ParseChessboard(board_text, board.board)) {
      std::cerr << "rig-sim: --board '" << board_text << "': expected COLSxROWS:SQUARE_MM, e.g. 9x6:20\n";
      return 2;
    }
    board_scene = std::make_unique<rigsim::BoardScene>(board, rig::CameraRigFromFile(rig));
    hook = [&board_scene](const camera::SimImage& im, double angle, uint32_t pulse) { board_scene->Fill(im, angle, pulse); };
  } else if (grow) {
    if (!o.turntable.climate.origin_unix) {
      std::cerr << "rig-sim: --grow needs --climate-origin-unix: the season's clock, whose t = 0 is sowing\n";
      return 2;
    }
    if (spec.growth.thermal_time_cd <= 0) spec.growth.thermal_time_cd = 1;  // the law is on; each turn sets the time
    growing.air = o.turntable.climate;
    growing_scene = std::make_unique<rigsim::GrowingScene>(spec, rig::CameraRigFromFile(rig), render, growing);
    hook = [&growing_scene](const camera::SimImage& im, double angle, uint32_t pulse) { growing_scene->Fill(im, angle, pulse); };
  } else if (!test_pattern) {
    auto plant = synth::GeneratePlant(spec);
    if (!plant) {
      std::cerr << "rig-sim: " << plant.error().message << "\n";
      return 2;
    }
    if (!truth_path.empty()) {
      std::ofstream out(truth_path);
      out << synth::GroundTruth(*plant).dump(2) << "\n";
      if (!out) {
        std::cerr << "rig-sim: cannot write " << truth_path << "\n";
        return 1;
      }
    }
    if (!views_dir.empty()) {
      if (auto ok = rigsim::RenderViewSet(*plant, rig, render, views, views_dir); !ok) {
        std::cerr << "rig-sim: " << ok.error().message << "\n";
        return 1;
      }
      std::printf("rig-sim: %d views of %s %s in %s/images, positions in %s/positions.txt\n", views.views, spec.species.c_str(),
                  spec.stage.c_str(), views_dir.c_str(), views_dir.c_str());
      return 0;
    }
    if (!truth_dir.empty()) std::filesystem::create_directories(truth_dir);
    scene = std::make_unique<rigsim::PlantScene>(*plant, rig::CameraRigFromFile(rig), render, truth_dir);
    hook = [&scene](const camera::SimImage& im, double angle, uint32_t pulse) { scene->Fill(im, angle, pulse); };
  }
  auto sim = rigsim::RigSim::Start(o, hook);
  if (!sim) {
    std::cerr << "rig-sim: " << sim.error().message << "\n";
    return 1;
  }
  g_rig = sim->get();
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const std::string showing = !board_text.empty() ? "chessboard " + board_text
                              : grow                ? spec.species + " growing, seed " + std::to_string(spec.seed)
                              : test_pattern        ? std::string("test pattern")
                                                    : spec.species + " " + spec.stage + " seed " + std::to_string(spec.seed);
  std::printf("rig-sim: turntable on %s, camera %s, %s\n", (*sim)->turntable_url().c_str(), (*sim)->camera_id().c_str(),
              showing.c_str());
  std::fflush(stdout);
  (*sim)->Run();
  return 0;
}

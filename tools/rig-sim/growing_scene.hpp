// A plant that grows on the table over a simulated season: before each turn (the first frame
// after a pause in the frames), the plant is grown anew to the thermal time the air has
// given it since sowing, along plant-synth's growth law, and each turn's truth is appended to a
// JSON-lines file. The air is the simulated controller's (its season clock and diurnal curve),
// so the thermal time here is the one phenorigd measures from the same controller.
#pragma once
#include <memory>
#include <mutex>
#include <string>

#include "plant-synth/plant.hpp"
#include "plant_scene.hpp"
#include "ports/sim/sim_board.hpp"

namespace phenorig::rigsim {

struct GrowingOptions {
  fw::sim::SimClimateOptions air;  // with its season clock (origin_unix): t = 0 is sowing
  double base_c = 0;               // the species' base temperature
  std::string truth_path;          // JSON lines, one per turn: time, thermal time, Haun stage, height
  double pause_s = 3;              // real seconds without a frame that end a turn
};

// Degree-days over [0, t_s] of the air's diurnal curve above base (the curve cut at base, as the
// daemon's hourly method cuts it), by the midpoint rule on one-minute steps.
double ThermalTimeOfAir(const fw::sim::SimClimateOptions& air, double base_c, double t_s);

class GrowingScene {
 public:
  GrowingScene(synth::PlantSpec spec, rig::CameraRig camera, RenderOptions render, GrowingOptions options);
  void Fill(const camera::SimImage& image, double table_angle_deg, uint32_t pulse);

 private:
  void Grow();

  synth::PlantSpec spec_;
  rig::CameraRig camera_;
  RenderOptions render_;
  GrowingOptions options_;
  std::unique_ptr<PlantScene> scene_;
  double last_frame_wall_s_ = -1e300;
  std::mutex mutex_;
};

}  // namespace phenorig::rigsim

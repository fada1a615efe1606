#include "growing_scene.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "plant-synth/ground_truth.hpp"
#include "util/clock.hpp"

namespace phenorig::rigsim {

double ThermalTimeOfAir(const fw::sim::SimClimateOptions& air, double base_c, double t_s) {
  const double step = 60;
  double sum = 0;
  for (double t = 0; t < t_s; t += step) {
    const double dt = std::min(step, t_s - t);
    sum += std::max(0.0, fw::sim::SimClimate::TemperatureAt(air, t + dt / 2) - base_c) * dt;
  }
  return sum / air.day_s;
}

GrowingScene::GrowingScene(synth::PlantSpec spec, rig::CameraRig camera, RenderOptions render, GrowingOptions options)
    : spec_(std::move(spec)), camera_(std::move(camera)), render_(std::move(render)), options_(std::move(options)) {}

void GrowingScene::Grow() {
  const double t = options_.air.TimeS(0);
  synth::PlantSpec spec = spec_;
  spec.growth.thermal_time_cd = ThermalTimeOfAir(options_.air, options_.base_c, t);
  auto plant = synth::GeneratePlant(spec);
  nlohmann::json line = {{"time_s", t}, {"thermal_time_cd", spec.growth.thermal_time_cd}};
  if (!plant) {
    // Too young or too old for the law: the table stays as it was, and the truth says why.
    line["error"] = plant.error().message;
    std::fprintf(stderr, "rig-sim: at %.0f degree-days: %s\n", spec.growth.thermal_time_cd, plant.error().message.c_str());
  } else {
    const nlohmann::ordered_json truth = synth::GroundTruth(*plant);
    line["haun_stage"] = truth["haun_stage"];
    line["plant_height_m"] = truth["plant_height_m"];
    line["leaf_count"] = truth["leaf_count"];
    scene_ = std::make_unique<PlantScene>(*plant, camera_, render_, "");
  }
  if (!options_.truth_path.empty()) {
    std::ofstream out(options_.truth_path, std::ios::app);
    out << line.dump() << "\n";
  }
}

void GrowingScene::Fill(const camera::SimImage& image, double table_angle_deg, uint32_t pulse) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = WallSeconds();
  if (now - last_frame_wall_s_ > options_.pause_s) Grow();
  last_frame_wall_s_ = now;
  if (scene_) {
    scene_->Fill(image, table_angle_deg, pulse);
  } else {
    std::fill(image.data, image.data + image.size, uint8_t{0});
  }
}

}  // namespace phenorig::rigsim

#include "plant_scene.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

namespace phenorig::rigsim {

PlantScene::PlantScene(const synth::Plant& plant, const rig::CameraRig& camera, RenderOptions options, std::string truth_dir)
    : renderer_(plant, options), camera_(camera), truth_dir_(std::move(truth_dir)) {}

void PlantScene::Fill(const camera::SimImage& image, double angle_deg, uint32_t pulse) {
  const rig::Pinhole pin = camera_.intrinsics.Resized(image.width, image.height);
  const Eigen::Isometry3d pose = camera_.TableToCamera(angle_deg);
  std::vector<uint8_t> labels;
  std::vector<uint8_t> rgb;
  uint8_t* target = image.data;
  if (!image.rgb) {  // Mono8: render in colour, then take the luminance
    rgb.resize(static_cast<size_t>(image.width) * image.height * 3);
    target = rgb.data();
  }
  renderer_.Render(pin, pose, angle_deg, pulse, target, truth_dir_.empty() ? nullptr : &labels);
  if (!image.rgb)
    for (size_t i = 0; i < static_cast<size_t>(image.width) * image.height; ++i)
      image.data[i] = static_cast<uint8_t>((77 * rgb[3 * i] + 150 * rgb[3 * i + 1] + 29 * rgb[3 * i + 2]) >> 8);
  if (truth_dir_.empty()) return;

  std::lock_guard<std::mutex> lock(truth_mutex_);
  char name[32];
  std::snprintf(name, sizeof name, "/mask_%03u.png", pulse);
  cv::imwrite(truth_dir_ + name, cv::Mat(image.height, image.width, CV_8UC1, labels.data()));
  nlohmann::json pose_json = {{"pulse", pulse}, {"angle_deg", angle_deg}, {"width", pin.width}, {"height", pin.height},
                              {"fx", pin.fx}, {"fy", pin.fy}, {"cx", pin.cx}, {"cy", pin.cy}};
  std::vector<double> m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.push_back(pose.matrix()(r, c));
  pose_json["table_to_camera"] = m;
  std::ofstream(truth_dir_ + "/poses.jsonl", std::ios::app) << pose_json.dump() << "\n";
}

}  // namespace phenorig::rigsim

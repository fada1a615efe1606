// What rig-sim's camera shows: a plant-synth plant on the table, rendered through the rig file's
// camera at the table angle latched with each trigger pulse. With a truth folder it also writes,
// per frame, the label mask (mask_NNN.png, organ codes, 255 backdrop) and the true pose
// (poses.jsonl: pulse, angle, intrinsics, table-to-camera 4x4), for tests.
#pragma once
#include <mutex>
#include <string>

#include "camera/sim/sim_gige_camera.hpp"
#include "render/scene_renderer.hpp"

namespace phenorig::rigsim {

class PlantScene {
 public:
  PlantScene(const synth::Plant& plant, const rig::CameraRig& camera, RenderOptions options, std::string truth_dir);

  // The simulated camera's fill hook. Frames narrower than the rig's sensor are read out binned:
  // the intrinsics scale with the image.
  void Fill(const camera::SimImage& image, double table_angle_deg, uint32_t pulse);

 private:
  SceneRenderer renderer_;
  rig::CameraRig camera_;
  std::string truth_dir_;
  std::mutex truth_mutex_;
};

}  // namespace phenorig::rigsim

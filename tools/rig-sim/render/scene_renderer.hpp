// Renders a plant-synth scene (plant, pot, table, reference object) as the rig's camera sees it
// at a table angle: Embree ray casting, 2x2 supersampling, Lambert shading under a light fixed in
// the world, a procedural surface texture (so feature matching has something to find), and a
// plain backdrop that stays still while the table turns. Deterministic: the same scene, camera and
// angle give the same bytes.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "plant-synth/plant.hpp"
#include "rig/camera_geometry.hpp"

namespace phenorig::rigsim {

// Pixel labels: the organ (synth::Organ's value) that covers most of the pixel, or kBackdrop.
inline constexpr uint8_t kBackdrop = 255;

struct RenderOptions {
  std::array<uint8_t, 3> backdrop_rgb = {70, 80, 120};  // a blue-grey cloth behind the table
  double exposure_gain = 1.0;  // image brightness relative to the rig's set exposure
  double noise_sigma = 0;      // sensor noise, grey levels (seeded by the frame number)
  double vignetting = 0;       // relative darkening at the image corners, 0-1
  double blur_px = 0;          // defocus: Gaussian blur of this sigma in pixels, before the noise
  double exposure_jitter = 0;  // each frame's brightness varies by up to this fraction (auto exposure)
};

struct RenderedFrame {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;     // rows top first
  std::vector<uint8_t> labels;  // one per pixel
};

class SceneRenderer {
 public:
  SceneRenderer(const synth::Plant& plant, RenderOptions options = {});
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Into a caller's buffer (the simulated camera's), 3 bytes a pixel; labels when asked for.
  void Render(const rig::Pinhole& camera, const Eigen::Isometry3d& table_to_camera, double table_angle_deg,
              uint32_t frame_seed, uint8_t* rgb, std::vector<uint8_t>* labels = nullptr) const;
  RenderedFrame Render(const rig::CameraRig& rig, double table_angle_deg, uint32_t frame_seed = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phenorig::rigsim

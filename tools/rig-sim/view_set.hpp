// Photographs of the plant from around it, without the turntable: what a camera carried round a
// still plant takes. For testing reconstruction from images with unknown poses: each view's PNG
// under DIR/images/, and DIR/positions.txt with every camera's centre in the table frame (the
// format of `phenorig recon --poses`).
#pragma once
#include <string>
#include <vector>

#include "plant-synth/plant.hpp"
#include "render/scene_renderer.hpp"
#include "rig/rig_file.hpp"
#include "util/result.hpp"

namespace phenorig::rigsim {

struct ViewSetOptions {
  int views = 36;
  std::vector<double> elevations_deg;  // rings of views, split evenly; empty: the rig's elevation
  // positions.txt as a person would measure it: each centre off by this much (Gaussian, per
  // axis, seeded), as with a tape measure or a phone's own estimate.
  double positions_noise_m = 0;
  std::string format = "png";  // or "jpg" (quality 90, as a camera or phone saves photographs)
};

Result<void> RenderViewSet(const synth::Plant& plant, const rig::RigFile& rig, const RenderOptions& render,
                           const ViewSetOptions& options, const std::string& dir);

}  // namespace phenorig::rigsim

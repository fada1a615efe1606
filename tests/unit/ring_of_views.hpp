// The rig's ring of 36 frames, 10 degrees apart (each seeded by its number), rendered and classed
// as carving takes them: for the tests of carving and of what follows it.
#pragma once
#include <vector>

#include "recon/carve_view.hpp"
#include "recon/silhouette.hpp"
#include "rig-sim/render/scene_renderer.hpp"

namespace phenorig::testing {

inline std::vector<recon::CarveView> RingOfViews(const rigsim::SceneRenderer& renderer, const rig::CameraRig& rig) {
  std::vector<recon::CarveView> views;
  for (int k = 0; k < 36; ++k) {
    const rigsim::RenderedFrame f = renderer.Render(rig, k * 10.0, static_cast<uint32_t>(k));
    recon::CarveView v;
    v.camera = rig.intrinsics;
    v.table_to_camera = rig.TableToCamera(k * 10.0);
    v.rgb = cv::Mat(f.height, f.width, CV_8UC3, const_cast<uint8_t*>(f.rgb.data())).clone();
    v.classes = recon::ClassifyPixels(v.rgb, {});
    views.push_back(v);
  }
  return views;
}

}  // namespace phenorig::testing

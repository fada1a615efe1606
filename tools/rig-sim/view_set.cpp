#include "view_set.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

namespace phenorig::rigsim {
namespace fs = std::filesystem;

Result<void> RenderViewSet(const synth::Plant& plant, const rig::RigFile& rig, const RenderOptions& render,
                           const ViewSetOptions& o, const std::string& dir) {
  if (o.format != "png" && o.format != "jpg") return Fail(ErrorCode::kInvalidArgument, "view format must be png or jpg, not '" + o.format + "'");
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "images", ec);
  if (ec) return Fail(ErrorCode::kIo, dir + ": cannot create (" + ec.message() + ")");
  std::vector<double> rings = o.elevations_deg;
  if (rings.empty()) rings.push_back(rig.acquisition.camera_elevation_deg);
  const SceneRenderer renderer(plant, render);
  std::ofstream positions(fs::path(dir) / "positions.txt");
  positions << "# camera centres in the table frame, metres: NAME X Y Z\n";
  positions.precision(9);
  std::mt19937 rng(1234);
  std::normal_distribution<double> off(0, o.positions_noise_m > 0 ? o.positions_noise_m : 1e-300);
  for (int k = 0; k < o.views; ++k) {
    const size_t ring = static_cast<size_t>(k) % rings.size();
    const int per_ring = (o.views + static_cast<int>(rings.size()) - 1) / static_cast<int>(rings.size());
    const int j = k / static_cast<int>(rings.size());
    // Rings interleave, each offset by half its step so no two views share a bearing.
    const double angle = 360.0 * (j + 0.5 * ring / rings.size()) / per_ring;
    rig::RigFile at = rig;
    at.acquisition.camera_elevation_deg = rings[ring];
    const rig::CameraRig camera = rig::CameraRigFromFile(at);
    const RenderedFrame f = renderer.Render(camera, angle, static_cast<uint32_t>(k + 1));
    char name[32];
    std::snprintf(name, sizeof name, "view_%03d.%s", k, o.format == "jpg" ? "jpg" : "png");
    cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<uint8_t*>(f.rgb.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    const std::string path = (fs::path(dir) / "images" / name).string();
    if (!cv::imwrite(path, bgr, {cv::IMWRITE_JPEG_QUALITY, 90})) return Fail(ErrorCode::kIo, path + ": cannot write");
    Eigen::Vector3d c = camera.TableToCamera(angle).inverse().translation();
    if (o.positions_noise_m > 0) c += Eigen::Vector3d(off(rng), off(rng), off(rng));
    positions << name << " " << c.x() << " " << c.y() << " " << c.z() << "\n";
  }
  if (!positions) return Fail(ErrorCode::kIo, dir + "/positions.txt: cannot write");
  return {};
}

}  // namespace phenorig::rigsim

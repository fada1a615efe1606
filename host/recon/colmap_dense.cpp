#include "colmap_dense.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "colmap_cli.hpp"
#include "traits/io/cloud_io.hpp"
#include "util/subprocess.hpp"

namespace phenorig::recon {
namespace fs = std::filesystem;

std::optional<bool> CudaInBanner(const std::string& banner) {
  if (banner.find("without CUDA") != std::string::npos) return false;
  if (banner.find("with CUDA") != std::string::npos) return true;
  return std::nullopt;
}

Result<bool> ColmapHasCuda(const std::string& binary, const std::string& log) {
  std::string banner;
  auto run = RunProcess({binary, "-h"}, log, [&](const std::string& line) {
    if (banner.size() < 4096) banner += line + "\n";
  });
  if (!run) return tl::unexpected(run.error());
  const std::optional<bool> cuda = CudaInBanner(banner);
  if (!cuda)
    return Fail(ErrorCode::kInvalidArgument, binary + " -h says neither \"with CUDA\" nor \"without CUDA\": is it COLMAP 3? (log: " + log + ")");
  return *cuda;
}

Result<traits::Cloud> DenseStereoInWorkspace(const std::string& binary, const std::string& workspace_dir,
                                             const std::string& log, const ColmapProgress& progress) {
  // Geometric consistency: each depth must agree with the other views' maps, which is what keeps
  // the fused cloud free of the floating speckles photometric depths leave on a plain backdrop.
  if (auto ok = colmap::Run(binary, "patch_match_stereo",
                            {"--workspace_path", workspace_dir, "--workspace_format", "COLMAP",
                             "--PatchMatchStereo.geom_consistency", "1"},
                            log, progress);
      !ok)
    return tl::unexpected(ok.error());
  const std::string fused = (fs::path(workspace_dir) / "fused.ply").string();
  if (auto ok = colmap::Run(binary, "stereo_fusion",
                            {"--workspace_path", workspace_dir, "--workspace_format", "COLMAP", "--input_type", "geometric",
                             "--output_path", fused},
                            log, progress);
      !ok)
    return tl::unexpected(ok.error());
  if (!fs::exists(fused)) return Fail(ErrorCode::kIo, "COLMAP stereo_fusion wrote no " + fused + " (log: " + log + ")");
  auto cloud = traits::ReadCloud(fused);
  if (!cloud) return Fail(cloud.error().code, "COLMAP's fused cloud: " + cloud.error().message);
  if (cloud->empty()) return Fail(ErrorCode::kInvalidArgument, "COLMAP's stereo_fusion fused no points (log: " + log + ")");
  if (!cloud->has_rgb()) return Fail(ErrorCode::kInvalidArgument, fused + " has no colours: the plant cannot be told from the rest");
  return cloud;
}

Result<traits::Cloud> DenseStereo(const std::string& binary, const std::string& images_dir, const std::string& model_dir,
                                  const std::string& workspace_dir, const std::string& log, const ColmapProgress& progress) {
  std::error_code ec;
  fs::create_directories(workspace_dir, ec);
  if (ec) return Fail(ErrorCode::kIo, workspace_dir + ": cannot create (" + ec.message() + ")");
  if (auto ok = colmap::Run(binary, "image_undistorter",
                            {"--image_path", images_dir, "--input_path", model_dir, "--output_path", workspace_dir,
                             "--output_type", "COLMAP"},
                            log, progress);
      !ok)
    return tl::unexpected(ok.error());
  return DenseStereoInWorkspace(binary, workspace_dir, log, progress);
}

}  // namespace phenorig::recon

// COLMAP's own dense step, for a COLMAP built with CUDA: patch_match_stereo (a depth and normal
// map per image by PatchMatch, checked for geometric consistency across views) then stereo_fusion
// (the maps fused into one coloured cloud), on a workspace of undistorted images. Debian's COLMAP
// is built without CUDA and refuses both; `colmap -h` says which build is installed, so the
// choice is made at run time. The fused cloud is in the sparse model's frame: with the turntable's
// poses, or a model aligned to camera positions, that is the metric table frame carving uses.
#pragma once
#include <optional>
#include <string>

#include "colmap_runner.hpp"
#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::recon {

// "with CUDA" or "without CUDA" in the banner of `colmap -h` (COLMAP 3.x prints one of them);
// an error when the binary cannot be run or says neither.
Result<bool> ColmapHasCuda(const std::string& binary, const std::string& log);

// The banner's verdict read from its text (the part ColmapHasCuda parses).
std::optional<bool> CudaInBanner(const std::string& banner);

// image_undistorter of the sparse model in model_dir (of the images in images_dir) into
// workspace_dir, then patch_match_stereo and stereo_fusion there. Returns the fused cloud
// (colours and normals as COLMAP writes them); workspace_dir/fused.ply stays.
Result<traits::Cloud> DenseStereo(const std::string& binary, const std::string& images_dir, const std::string& model_dir,
                                  const std::string& workspace_dir, const std::string& log, const ColmapProgress& progress);

// The same on a workspace image_undistorter already made.
Result<traits::Cloud> DenseStereoInWorkspace(const std::string& binary, const std::string& workspace_dir,
                                             const std::string& log, const ColmapProgress& progress);

}  // namespace phenorig::recon

// Dense geometry on the CPU: the visual hull of the plant (and reference object) from calibrated
// silhouettes, carved coarse to fine. A cell is removed when, in some view, the disc that bounds
// its projection is all background; it is kept unsplit-tested when that disc is all foreground in
// every view; otherwise it is split, down to the final voxel size, where a voxel stays when the
// disc of half its side touches the silhouette in every view. The plant must be wholly inside
// every view: what projects outside one is carved. The surface voxels become points, coloured
// from the views that see them (a depth buffer per view decides which do), with normals from
// their empty neighbours and a "class" scalar: the object class (plant, reference, unknown) most
// views show there.
//
// What carving cannot do: concavities that no silhouette shows stay filled, and from one ring of
// views at one elevation a thin horizontal leaf keeps a lens-shaped bulge above and below it
// (about tan(elevation) x its half-width). recon.json reports the carving as such.
#pragma once
#include <opencv2/core.hpp>

#include <functional>
#include <string>
#include <vector>

#include "rig/camera_geometry.hpp"
#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::recon {

struct CarveView {
  rig::Pinhole camera;
  Eigen::Isometry3d table_to_camera;
  cv::Mat classes;  // CV_8UC1 PixelClass
  cv::Mat rgb;      // CV_8UC3, RGB order
};

struct CarveOptions {
  double radius_m = 0.4;          // the working volume: a cylinder about the table axis ...
  double z_min_m = -0.25, z_max_m = 1.0;  // ... between these heights (table frame)
  double voxel_m = 0.002;         // final resolution
  double coarse_voxel_m = 0.032;  // first level; halved down to voxel_m
  // Above this height (the pot rim, z = 0) pixels of unknown class (pot, soil) carve like
  // background; below it they may hide the reference object, so they do not.
  double unknown_is_empty_above_z_m = 0.0;
  // A cell goes only when this many views see nothing there. One view may miss a thin blade seen
  // edge-on (it narrows below a pixel and its colour mixes with the backdrop); requiring two
  // keeps it, and fattens the hull only where two views' silhouettes disagree.
  int min_empty_views = 2;
};

struct CarveStats {
  std::vector<size_t> cells_per_level;
  size_t final_voxels = 0, surface_voxels = 0;
  double seconds = 0;
};

using CarveProgress = std::function<void(int level, int levels)>;

Result<traits::Cloud> Carve(const std::vector<CarveView>& views, const CarveOptions& options, CarveStats* stats = nullptr,
                            const CarveProgress& progress = {});

}  // namespace phenorig::recon

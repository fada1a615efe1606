// The plant's surface from its carved voxels: each surface voxel's centre moved to the surface the
// voxels and the views give, with a normal from the local surface, the colour of the views that
// see it, and more points where the frames resolve finer than the voxels.
//
// Why: carving leaves points on the voxel grid (1-2 mm steps on every slanted leaf) with normals
// that are the voxels' face directions (six of them); leaf widths, angles and areas are measured
// on that staircase.
//
// How, per point:
// 0. The silhouettes at sub-voxel steps: moved in along its voxel's normal to where the views
//    hold it as carving does (a voxel is kept while any part of it may be plant, so its centre
//    lies up to a voxel and the edge slack outside: a 3 mm stem carved at 2 mm is 8 mm wide).
// 1. Its neighbourhood (voxel centres within `neighbourhood_voxels`) by principal components: a
//    sheet (a leaf: one small axis) is fitted by its plane and the point projected onto it, which
//    also takes a leaf one or two voxels thick to its middle; a tube (a stem, a petiole: one long
//    axis, round across) by its axis and median radius, and the point put on that cylinder;
//    anything else (a tip, a fork) keeps its centre. The normal is the plane's or the cylinder's,
//    turned to the voxels' outward side.
// 2. On a sheet, the depth along the ray of the view that sees it most squarely: searched a
//    voxel either side for where that view and its partners agree (the NCC of a patch on the
//    fitted plane, high-passed), to a tenth of a step by a parabola through the peak. Taken only
//    where the agreement is clear (a peak of at least `ncc_min`, above the ends of the search by
//    `peak_contrast`, not at an end): where the texture does not resolve it, the plane stands.
// 3. Its colour: the views that see it (their depth buffers), bilinear at its projection,
//    weighted by how squarely they see it.
// 4. On a sheet whose voxels are coarser than the best view's pixels, more points: a grid on the
//    fitted plane at the pixel's footprint (up to `max_points_per_voxel` a side), those inside the
//    voxel's cube and on the plant in the best view, each with the point's normal and colour.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "carve_view.hpp"
#include "space_carving.hpp"
#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::recon {

enum class SurfaceMode { kRefined, kVoxels };
inline constexpr std::array<const char*, 2> kSurfaceModeNames = {"refined", "voxels"};

struct SurfaceOptions {
  SurfaceMode mode = SurfaceMode::kRefined;
  double neighbourhood_voxels = 2.5;  // the local surface: voxel centres within this many voxels
  double silhouette_search_voxels = 2.0;  // how far in a centre may move to meet the silhouettes
  double search_voxels = 3.0;         // the depth search along the best ray: this far either side
  int search_steps = 8;               // per voxel of search
  double ncc_min = 0.6;               // the views must agree this well ...
  double peak_contrast = 0.1;        // ... and this much better than at the search's ends
  int patch_radius_px = 3;            // a 7x7 px patch
  double partner_angle_deg = 30;      // the best view's partners, as in photo-consistency
  double high_pass_sigma_px = 4;
  double texture_min_grey = 3;
  bool densify = true;
  int max_points_per_voxel = 4;       // a side: up to 16 points in a voxel's cube
  // Empty, or what is wrong with the options, naming `where` (a rig file's table, a flag).
  std::string Check(const std::string& where) const;
};

struct SurfaceStats {
  size_t sheets = 0, tubes = 0, kept = 0;  // points by their neighbourhood's shape
  size_t moved_in = 0;                     // points the silhouettes moved in
  size_t depth_by_views = 0;               // sheet points whose depth the views settled
  size_t added = 0;                        // points added where the pixels are finer than the voxels
  double median_shift_m = 0;               // how far a point moved from its voxel's centre
  double seconds = 0;
  nlohmann::ordered_json ToJson() const;
};

// Refines `cloud` (the surface voxel centres `carving` made, with their outward normals) in place.
void RefineSurface(const std::vector<CarveView>& views, const CarveOptions& carving, const SurfaceOptions& options,
                   traits::Cloud& cloud, SurfaceStats* stats = nullptr);

}  // namespace phenorig::recon

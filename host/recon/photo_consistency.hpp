// Photo-consistency carving: what the views see through is removed from the visual hull.
//
// Why: silhouettes alone leave a lens above and below every leaf (from one ring of views at 30
// degrees, a flat leaf's hull rises about tan(30) x its half-width above it: 10-17 mm on a
// soybean leaf), and the plant's height is the top of the topmost lens.
//
// How, per view (the reference) and per pixel of a grid on its plant silhouette: the ray enters
// the hull at the reference's depth buffer of the hull's surface, and is followed inwards, up to
// `search_depth_m`, comparing the reference with its two partner views (the frames
// `partner_angle_deg` round the table either side): the normalised cross-correlation (NCC) of
// high-passed grey patches sampled on a small plane at each depth, the best of three
// orientations (facing the reference; level, the way most leaves lie; tangent to the hull where
// the ray entered, which is the surface's own plane where the hull is tight). A voxel of the lens projects onto different
// points of the leaf below it in different views, so their textures do not correlate; the leaf
// itself projects onto the same point in every view, and they do. The first depth whose mean
// NCC reaches `ncc_min` is the surface (refined to a tenth of a voxel, and moved forward to the
// first depth within `peak_tolerance` of that: where texture is too fine to resolve, agreement
// is broad, and the ray then carves only in front of all of it). Deeper agreements are not
// sought: inside a solid, three views' patches agree by chance now and then. Three checks before
// the ray carves: the surface must agree as well (within `cross_check_tolerance`) from each
// partner as reference with its own partners; at least half the depths crossed must have been
// judged (textured, on the plant in every view), for an unjudged one says nothing; and the
// surface must lie more than a voxel in. Then the hull voxels crossed, up to a voxel in front of
// the surface, are empty: the camera saw through them; with voxels finer than the rays' spacing,
// so are those beside the ray within half that spacing (the pixels the ray stands for). A voxel goes when rays from `min_votes`
// different views say so (rays of one view share its noise). NCC ignores the gain and offset
// between views, which change with the light as the table turns. Last, crumbs go: pieces of
// up to `max_crumb_voxels` that carving cut off a part more than four times their size.
//
// What it leaves: the lens below a leaf (no camera looks up), surfaces without texture, a stem
// thinner than a patch (the patches must lie on the plant), and everything when the pixels are
// too coarse to resolve texture (`max_pixel_m`): all keep their hull.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "carve_view.hpp"

namespace phenorig::recon {

struct VoxelSet;

struct PhotoConsistencyOptions {
  bool enabled = true;
  int patch_radius_px = 3;         // a (2r+1)^2 patch: 7x7 px, about 3 mm on a leaf at 0.6 m;
                                   // three orientations: facing the reference, level, and the hull's
  int pixel_step = 3;              // the rays: every third pixel each way of the silhouette
  double partner_angle_deg = 30;   // the partners: the frames nearest this far round either side
  double search_depth_m = 0.06;    // how deep into the hull each ray is searched (a 50 mm leaf's lens, seen at 30 degrees)
  double ncc_min = 0.6;            // the best depth's mean NCC must reach this to carve
  double peak_tolerance = 0.1;     // the surface: the first depth within this of the best NCC
  double cross_check_tolerance = 0.1;  // the partners as references may agree this much less
  double texture_min_grey = 3;     // a patch's standard deviation (high-passed grey levels)
  double high_pass_sigma_px = 4;   // the images are compared less their Gaussian-blurred selves
  int min_votes = 2;               // rays that must see through a voxel for it to go
  int passes = 2;                  // carving exposes new surface: search again
  int max_crumb_voxels = 8;        // pieces this small that carving cut off a larger part go
  // The views must resolve a leaf's texture (veins, blotches of a few millimetres); coarser than
  // this at the plant, the stage is skipped (recon.json says so) and the hull stays as carved.
  // Measured on plant-synth's texture (blotches of 2.5 and 8 mm): it works at 0.93-1.01 mm a
  // pixel (the simulated rig, and COLMAP's estimate of it) and finds false surfaces at 1.9 mm.
  double max_pixel_m = 0.0014;
};

struct PhotoConsistencyStats {
  std::string skipped;  // why the stage did not run, if it did not
  int passes = 0;
  size_t rays = 0, rays_carving = 0, removed = 0, crumbs_removed = 0;
  double seconds = 0;
};

// Carves `voxels` in place. Only voxels above `only_above_z_m` (the pot rim) go: the pot, soil
// and reference object keep their hull.
void RefineByPhotoConsistency(const std::vector<CarveView>& views, const PhotoConsistencyOptions& options,
                              double only_above_z_m, VoxelSet& voxels, PhotoConsistencyStats* stats);

}  // namespace phenorig::recon

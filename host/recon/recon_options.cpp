// ReconOptions::Check: every reconstruction setting in its range, whichever way it was set (the
// command line, a rig file, a re-run's options), before any work is done. Each is named as its
// command-line flag, or as its field where it has none.
#include <cmath>
#include <string>

#include "recon_pipeline.hpp"

namespace phenorig::recon {
namespace {

bool Within(double v, double lo, double hi) { return v >= lo && v <= hi; }  // false for NaN

}  // namespace

std::string ReconOptions::Check() const {
  const CarveOptions& c = carving;
  const PhotoConsistencyOptions& p = carving.photo;
  if (!Within(c.voxel_m, 0.00025, 0.05)) return "--voxel-mm: must be 0.25 to 50";
  if (!Within(c.coarse_voxel_m, c.voxel_m, 1.0)) return "carving coarse_voxel_m: must be the voxel size to 1 m";
  if (!Within(c.radius_m, 0.001, 5.0)) return "--volume-radius-m: must be over 0 and at most 5";
  if (!(std::isfinite(c.z_min_m) && std::isfinite(c.z_max_m) && c.z_min_m < c.z_max_m))
    return "--volume-z-min-m / --volume-z-max-m: the bottom must lie below the top";
  if (c.min_empty_views < 0 || c.min_empty_views > 360) return "--min-empty-views: must be 0 to 360";
  if (!Within(c.edge_slack_px, 0, 5) || !Within(c.broad_edge_slack_px, 0, 5) || !Within(c.thin_max_px, 0, 50))
    return "carving edge slack: must be 0 to 5 pixels (thin parts up to 50)";
  if (!Within(p.ncc_min, -1, 1)) return "--photo-ncc-min: must be -1 to 1";
  if (p.patch_radius_px < 1 || p.patch_radius_px > 10 || p.pixel_step < 1 || p.pixel_step > 32)
    return "photo-consistency: patch radius 1 to 10 and ray step 1 to 32 pixels";
  if (!Within(p.partner_angle_deg, 2, 90) || !Within(p.search_depth_m, 0.0001, 0.5) || p.min_votes < 1 || p.passes < 0 || p.passes > 10)
    return "photo-consistency: partners 2 to 90 degrees apart, a search 0.1 to 500 mm deep, 1 vote or more, 0 to 10 passes";
  if (!Within(self_check.min_coverage, 0, 1)) return "--min-coverage: must be 0 to 1";
  if (!Within(reference_size_m, 0.001, 1.0)) return "--reference-size-m: must be 1 mm to 1 m";
  for (const double v : segmentation.reference_rgb)
    if (!Within(v, 0, 255)) return "--reference-rgb: each of R, G, B must be 0 to 255";
  if (!Within(plant_radius_m, 0.001, 5.0)) return "the plant's radius must be over 0 and at most 5 m";
  if (colmap.threads < 1 || colmap.threads > 1024) return "--threads: must be 1 to 1024";
  if (colmap.max_features < 100 || colmap.max_features > 1000000) return "--max-features: must be 100 to 1000000";
  if (colmap.neighbours < 1) return "COLMAP neighbours: must be 1 or more";
  if (dense == DenseStep::kColmap && sparse == SparseStage::kNone)
    return "--dense colmap works from the sparse stage: not with --sparse none";
  return surface.Check("--surface options");
}

}  // namespace phenorig::recon

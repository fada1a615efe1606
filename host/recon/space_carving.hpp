// Dense geometry on the CPU: the visual hull of the plant (and reference object) from calibrated
// silhouettes, carved coarse to fine. A cell is removed when the disc that bounds its projection
// is all background in enough views (min_empty_views below); it is kept unsplit-tested when that
// disc is all foreground in every view; otherwise it is split, down to the final voxel size,
// where a voxel stays unless the disc of half its side, grown by the edge slack, misses the
// silhouette in that many views. The plant must be wholly inside
// every view: what projects outside one is carved. The surface voxels become points, coloured
// from the views that see them (a depth buffer per view decides which do), with normals from
// their empty neighbours and a "class" scalar: the object class (plant, reference, unknown) most
// views show there (above the pot rim: the object class nearest in each view's footprint, since
// only object pixels keep a voxel there).
//
// What silhouettes cannot do: concavities that no silhouette shows stay filled, and from one ring
// of views at one elevation a thin horizontal leaf keeps a lens-shaped bulge above and below it
// (about tan(elevation) x its half-width). Photo-consistency carving (photo_consistency.hpp) then
// removes what the views see and disagree on: the upper lens; the lower one no view sees.
#pragma once
#include <opencv2/core.hpp>

#include <functional>
#include <string>
#include <vector>

#include "carve_view.hpp"
#include "photo_consistency.hpp"
#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::recon {

struct CarveOptions {
  double radius_m = 0.4;          // the working volume: a cylinder about the table axis ...
  double z_min_m = -0.25, z_max_m = 1.0;  // ... between these heights (table frame)
  double voxel_m = 0.002;         // final resolution
  double coarse_voxel_m = 0.032;  // first level; halved down to voxel_m
  // Above this height (the pot rim, z = 0) pixels of unknown class (pot, soil) carve like
  // background; below it they may hide the reference object, so they do not.
  double unknown_is_empty_above_z_m = 0.0;
  // A cell goes only when this many views see nothing there; 0: the views in 35 degrees of arc
  // at their spacing (at least 2): 4 of a 36-view turn at 30 degrees elevation (lines of sight
  // 8.7 degrees apart), 6 of a 48-view one, 2 for views 20 degrees apart. The 35 is fitted to
  // the measurements below, the best count at each spacing. A blade
  // narrower than a pixel where the views meet it near edge-on vanishes from them (its colour
  // mixes with the backdrop), on both sides of the plant. Measured over five plants
  // (tools/accuracy-report.sh, 36 views 10 degrees apart): with 2, wheat's blade tips were lost
  // (length -21 mm) and soybean R2's width came 2.9 mm short; with 4, -6.8 and -0.9 mm, heights
  // unchanged, hull volumes up by 0.1-1.3 % (what the extra views no longer carve); with 9, wheat
  // -2.4 mm but hull volumes up to +4.6 %. On 24 photographs in two rings (nearest views 20
  // degrees apart), 3 put length and width 1.5-1.8 mm out where 2 kept them within 0.3 mm.
  int min_empty_views = 0;
  // The final voxel stays when its footprint comes this close to the silhouette: a pixel that a
  // leaf's edge or tip covers only in part may be classed background, so the silhouette can be a
  // pixel short. This full slack holds where the silhouette near the voxel is thin (its deepest
  // pixel within 5 px lies at most thin_max_px inside: a blade, a stem, a tip); at a broad
  // leaf's edge the pixel lost is only part of one, and a full pixel there pushes the hull out,
  // so it is broad_edge_slack_px. Measured over five plants (tools/accuracy-report.sh): a full
  // pixel everywhere put cotton V4's hull volume at +3.6 %; half a pixel everywhere lost
  // soybean's leaflet tips (length -3.2 mm) and wheat's (-8.9 mm); thin-aware, cotton +2.3 %,
  // lengths as with a full pixel. A thin limit of 2 px left wheat's side area at -3.1 %, 3 px at
  // -2.8 % (soybean V3's hull +2.4 and +2.9 %). 0 slack: leaf tips 2-5 mm short.
  double edge_slack_px = 1.0;
  double broad_edge_slack_px = 0.5;
  double thin_max_px = 3.0;
  // Then the hull's surface is carved further where the views disagree (photo_consistency.hpp).
  PhotoConsistencyOptions photo;
};

// The option's count, or for 0 the default for these views: 35 degrees over the median angle
// (seen from the table's centre) between a view and its nearest neighbour, at least 2.
int MinEmptyViews(const CarveOptions& o, const std::vector<CarveView>& views);

struct CarveStats {
  int min_empty_views = 0;  // as used
  std::vector<size_t> cells_per_level;
  size_t final_voxels = 0, surface_voxels = 0;
  PhotoConsistencyStats photo;
  double seconds = 0;
};

// step of steps: the carving levels, then the photo-consistency stage.
using CarveProgress = std::function<void(int step, int steps)>;

Result<traits::Cloud> Carve(const std::vector<CarveView>& views, const CarveOptions& options, CarveStats* stats = nullptr,
                            const CarveProgress& progress = {});

}  // namespace phenorig::recon

// A reconstruction checked against its own frames: the plant cloud projected back into every
// view and compared with that view's plant silhouette. Coverage is the share of the plant's
// pixels the cloud explains (a plant carved away, a stem lost, a pose that is off: it falls);
// the outside share is the share of the cloud's projections that land off the silhouette (a
// hull that bulges, strays). A result below the coverage bound is marked suspect, with the views
// that are worst. Also reported: a plant that touches a frame's edge (part of it may be out of
// view) and a cloud that touches the working volume's bounds (part of it may have been cut off).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "carve_view.hpp"
#include "traits/cloud.hpp"

namespace phenorig::recon {

struct SelfCheckOptions {
  double min_coverage = 0.90;  // below this share of the plant's pixels explained: suspect
  double slack_px = 1.5;       // a projection this near the silhouette is on it (edge pixels mix)
  int min_blob_px = 12;        // plant-coloured pieces smaller than this are sensor noise, not plant
};

struct ViewCheck {
  int view = 0;
  size_t plant_pixels = 0;
  double coverage = 0;       // of this view's plant pixels, the share the cloud covers
  double outside = 0;        // of the cloud's points in this view, the share off the silhouette
  bool touches_edge = false; // plant pixels on the frame's border
};

struct SelfCheck {
  double coverage = 0;       // over every view's plant pixels together
  double outside_share = 0;  // over every view's projections together
  std::vector<ViewCheck> views;
  int views_touching_edge = 0;
  bool touches_volume = false;  // cloud points within two voxels of the working volume's bounds
  bool suspect = false;
  std::string reason;           // why it is suspect, in one line
  std::vector<std::string> warnings;  // the plant at a frame's edge or the volume's bounds
  nlohmann::ordered_json ToJson() const;
};

// The views' plant silhouettes, cleaned of noise, to check points against.
class Silhouettes {
 public:
  Silhouettes(const std::vector<CarveView>& views, const SelfCheckOptions& options = {});
  // Of the points' projections that fall in a frame, the share that land on the silhouette:
  // near 1 for a part of the plant, near 0 for hull that noise held up.
  double Support(const std::vector<Eigen::Vector3f>& points) const;
  // `voxel_m`: the cloud's point spacing (each point stands for a voxel's footprint).
  // `volume_radius_m`, `volume_z_min_m`, `volume_z_max_m`: the working volume (a cylinder about
  // the table axis) whose bounds a plant should not reach.
  SelfCheck Check(const traits::Cloud& plant, double voxel_m, double volume_radius_m, double volume_z_min_m,
                  double volume_z_max_m) const;

 private:
  const std::vector<CarveView>& views_;
  SelfCheckOptions options_;
  std::vector<cv::Mat> plant_, near_plant_;  // per view: the silhouette, and it grown by the slack
};

}  // namespace phenorig::recon

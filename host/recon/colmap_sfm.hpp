// Full structure from motion for images from elsewhere (no turntable record): COLMAP's SIFT
// features with one unknown camera (SIMPLE_RADIAL, its focal length and distortion estimated),
// matching (all pairs up to 100 images, else each with its 20 nearest in file order), the
// incremental mapper, then - where approximate camera positions are given - model_aligner to them
// for the metric frame and scale. The images are undistorted (image_undistorter) so that the
// result's cameras are pinholes that carving can use.
#pragma once
#include <string>
#include <vector>

#include "colmap_cli.hpp"
#include "colmap_runner.hpp"

namespace phenorig::recon {

struct SfmResult {
  SparseModel model;               // of the largest model the mapper made
  int images_total = 0;
  int models = 0;                  // how many separate models the mapper made
  bool narrow_initial_pair = false;  // the mapper had to start from a pair under 16 degrees apart
  bool aligned = false;            // to the given positions: metric, in their frame
  double alignment_rms_m = 0;      // the registered cameras' distance from their given positions
  int alignment_images = 0;
  std::string undistorted_dir;     // images/ of undistorted frames, as the views below name them
  std::map<int, rig::Pinhole> cameras;
  std::vector<colmap::ModelImage> views;
};

// `positions_file`: lines "IMAGE_NAME X Y Z", each camera's centre in the frame wanted (metres);
// empty for none (the model then has COLMAP's arbitrary frame and scale).
Result<SfmResult> ReconstructUnknownPoses(const std::string& images_dir, const std::vector<std::string>& names,
                                          const std::string& work_dir, const std::string& positions_file,
                                          const ColmapOptions& options, const ColmapProgress& progress = {});

// Reads a positions file: name -> centre. The message names the line that is wrong.
Result<std::map<std::string, Eigen::Vector3d>> ReadPositions(const std::string& path);

}  // namespace phenorig::recon

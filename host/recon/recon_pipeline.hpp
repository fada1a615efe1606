// A scan folder to a metric plant cloud: frames -> silhouettes -> space carving with the known
// turntable poses -> reference-object scale check -> the plant's voxels (by the class the views
// give them), cropped to the plant's
// cylinder -> plant.ply and recon.json in the output folder. Each stage reports its time; a
// failure leaves what was computed before it in the output folder and names the stage.
#pragma once
#include <array>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "colmap_runner.hpp"
#include "self_check.hpp"
#include "silhouette.hpp"
#include "space_carving.hpp"
#include "surface_refine.hpp"
#include "util/result.hpp"

namespace phenorig::recon {

enum class SparseStage { kAuto, kColmap, kNone };
inline constexpr std::array<const char*, 3> kSparseStageNames = {"auto", "colmap", "none"};
enum class DenseStep { kCarving, kColmap };
inline constexpr std::array<const char*, 2> kDenseStepNames = {"carving", "colmap"};

struct ReconOptions {
  SegmentationOptions segmentation;
  CarveOptions carving;
  double reference_size_m = rig::ReferenceObject::kDefaultSizeM;  // the rig's reference object ...
  std::string reference_shape = "sphere";  // ... and its shape
  double plant_radius_m = 0.35;        // crop: the plant's cylinder about the table axis ...
  double plant_z_min_m = -0.005;       // ... from just below the pot rim
  // The plant is one piece: pieces farther than this from it are strays (noise held up by
  // speckles on a dark backdrop), and go.
  double max_stray_gap_m = 0.02;
  // ... unless their projections land on the frames' plant silhouettes at least this often.
  double min_piece_support = 0.5;
  // Reference vs calibrated scale beyond this: a warning (1 %, a tenth of the 10 % a weekly
  // growth increment can be, so a scale error never passes for growth). The sphere spans
  // some 46 pixels at 1280x1024; its limb, fitted to a few hundredths of a pixel along rays,
  // gives its size to about 0.2 %.
  double scale_warning = 0.01;
  bool keep_scene = false;             // also write scene.ply: everything carved, unfiltered
  SelfCheckOptions self_check;         // the cloud against its own frames
  // The sparse stage (COLMAP features, matches, triangulation with the known poses), which
  // checks the poses by its reprojection error: "auto" runs it when COLMAP is installed,
  // "colmap" requires it, "none" skips it.
  SparseStage sparse = SparseStage::kAuto;
  // The dense step: "carving" (space carving then photo-consistency, on the CPU) or "colmap"
  // (COLMAP's patch_match_stereo and stereo_fusion, which need a COLMAP built with CUDA; after
  // the sparse stage, so not with sparse "none").
  DenseStep dense = DenseStep::kCarving;
  // After carving, the plant's surface from its voxels and views (surface_refine.hpp).
  SurfaceOptions surface;
  ColmapOptions colmap;
  // Empty, or the first option out of its range, named as its command-line flag.
  std::string Check() const;
};

using ReconProgress = std::function<void(const std::string& stage, double fraction)>;

// Keeps the plant's largest connected piece (points within `link_m` of each other), every piece
// within `max_gap_m` of what is kept (a leaf tip that carving parted from its leaf) and every
// farther piece `confirmed` vouches for (the frames show plant where it projects: a stem broken
// where it vanished from a few views, and the pods above the break); drops the rest: bits of hull
// that speckles of sensor noise on a dark backdrop held up in every view. Returns how many
// points went.
using PieceConfirmed = std::function<bool(const std::vector<Eigen::Vector3f>& piece)>;
size_t RemoveStrayPieces(traits::Cloud& plant, double link_m, double max_gap_m, const PieceConfirmed& confirmed = {});

// The rig's reference object as reconstruction looks for it (shape, size, colour).
void UseReference(const rig::ReferenceObject& reference, ReconOptions& options);
// The reference object a scan folder's scan.json records (from its rig file), if it does.
std::optional<rig::ReferenceObject> ScanReference(const std::string& scan_dir);

// Returns recon.json's content (also written to out_dir/recon.json).
Result<nlohmann::ordered_json> ReconstructScan(const std::string& scan_dir, const std::string& out_dir,
                                               const ReconOptions& options, const ReconProgress& progress = {});

// Images from elsewhere, without a turntable record: structure from motion, then, where
// `positions_file` gives the cameras' centres (lines "NAME X Y Z", metres, in the table frame: z
// up, z = 0 at the pot rim, the plant's axis at x = y = 0), alignment to them and the same
// carving, scale check and plant crop as a scan. Without positions only the sparse model is made.
Result<nlohmann::ordered_json> ReconstructImages(const std::string& images_dir, const std::string& out_dir,
                                                 const std::string& positions_file, const ReconOptions& options,
                                                 const ReconProgress& progress = {});

}  // namespace phenorig::recon

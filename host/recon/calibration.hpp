// Calibration of the rig's camera from a scan of a chessboard lying on the turntable: the table
// turns the board through known angles while the camera takes it (`phenorig acquire` with the
// board where the plant goes). OpenCV finds the corners and the intrinsics and lens distortion;
// the board's poses across the turn give the table's axis (the axis of their relative
// rotations, the centre of the circle the board traces), so the camera-to-table transform comes
// out in the table frame the rest of phenorig uses: z up the axis, z = 0 at the pot rim (the
// board's face lies `height_m` above it), the camera on the -y side at angle 0.
//
// A board that lies flat in every view is one plane turned within itself: it cannot separate the
// principal point from the focal length, so the principal point is then held at the image
// centre and the aspect ratio at 1 (and the result says so). Frames with the board tilted (on a
// wedge) lift that restriction. Likewise lens distortion is measured only when the corners reach
// 60 % of the way to the image's corners (a board held near the edges of the view).
#pragma once
#include <string>
#include <vector>

#include "rig/chessboard.hpp"
#include "rig/rig_file.hpp"
#include "store/scan_folder.hpp"
#include "util/result.hpp"

namespace phenorig::recon {

using rig::Chessboard;

struct CameraCalibration {
  rig::Calibration calibration;
  int views_used = 0;
  std::vector<std::string> views_rejected;  // "file: why"
  bool principal_point_fixed = false;
  bool distortion_fixed = false;  // held at zero: the corners stayed near the image centre
  double edge_reach = 0;          // the farthest corner from the centre, over the half diagonal
  double turntable_rms_px = 0;  // the corners reprojected through camera x Rz(angle) x board
  double distance_m = 0;        // the camera centre from the axis point at the pot rim ...
  double elevation_deg = 0;     // ... and its elevation above the horizontal
};

Result<CameraCalibration> CalibrateFromScan(const store::ScanFolder& scan, const Chessboard& board);

}  // namespace phenorig::recon

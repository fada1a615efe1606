#include "calibrate_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "imaging_commands.hpp"
#include "recon/calibration.hpp"

namespace phenorig::app {
namespace {

struct CalibrateArgs {
  std::string scan, board = "9x6:20", out;
  double board_height_m = 0;
};

int Run(const CalibrateArgs& a) {
  recon::Chessboard board;
  if (!rig::ParseChessboard(a.board, board)) {
    std::cerr << "phenorig calibrate: --board '" << a.board << "': expected COLSxROWS:SQUARE_MM (inner corners), e.g. 9x6:20\n";
    return 2;
  }
  board.height_m = a.board_height_m;
  auto scan = store::ReadScanFolder(a.scan, /*allow_missing=*/true);
  if (!scan) {
    std::cerr << "phenorig calibrate: " << scan.error().message << "\n";
    return 1;
  }
  std::fprintf(stderr, "finding the board in %zu frames\n", scan->frames.size());
  auto result = recon::CalibrateFromScan(*scan, board);
  if (!result) {
    std::cerr << "phenorig calibrate: " << result.error().message << "\n";
    return 1;
  }
  const rig::Calibration& c = result->calibration;
  if (auto ok = rig::WriteCalibrationFile(a.out, c); !ok) {
    std::cerr << "phenorig calibrate: " << ok.error().message << "\n";
    return 1;
  }
  std::printf("%s: %d of %zu views, reprojection %.3f px (OpenCV), %.3f px through the turntable model\n", a.out.c_str(),
              result->views_used, scan->frames.size(), c.rms_px, result->turntable_rms_px);
  std::printf("intrinsics at %dx%d: fx %.2f fy %.2f cx %.2f cy %.2f; distortion k1 %.5f k2 %.5f p1 %.5f p2 %.5f\n", c.width,
              c.height, c.fx, c.fy, c.cx, c.cy, c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3]);
  std::printf("camera: %.4f m from the axis at the pot rim, %.2f deg above the horizontal\n", result->distance_m,
              result->elevation_deg);
  if (result->principal_point_fixed)
    std::printf("note: the board lay flat in every view, so the principal point is held at the image centre; add frames "
                "with the board tilted to measure it\n");
  if (result->distortion_fixed)
    std::printf("note: the board's corners reached only %.0f%% of the way to the image corners, too little to measure lens "
                "distortion; it is held at zero (add frames with the board near the edges of the view)\n",
                100 * result->edge_reach);
  for (const auto& r : result->views_rejected) std::printf("left out: %s\n", r.c_str());
  if (result->turntable_rms_px > 1.0)
    std::printf("warning: the turntable model misses the corners by %.2f px RMS: check that the board did not slide and "
                "the angles in scan.json are the table's\n", result->turntable_rms_px);
  std::printf("use it: [camera] calibration = \"%s\" in the rig file (relative to the rig file)\n", a.out.c_str());
  return 0;
}

}  // namespace

void AddCalibrateCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* c = app.add_subcommand("calibrate", std::string(ImagingCommandDescription("calibrate")));
  c->add_option("--scan", a->scan, "Scan folder of the board (phenorig acquire with the board where the plant goes)")->required();
  c->add_option("--board", a->board, "The board: inner corners and square size, COLSxROWS:SQUARE_MM")->capture_default_str();
  c->add_option("--board-height-m", a->board_height_m, "The board's face above the pot rim (negative below it)")->capture_default_str();
  c->add_option("--out", a->out, "Calibration file to write (TOML); the rig file names it as [camera] calibration")->required();
  c->footer(
      "Put the board flat on the turntable, off the axis, and scan it (e.g. `phenorig acquire --images 12`). The table's\n"
      "angles and the board's poses give the axis; frames with the board tilted on a wedge also measure the principal\n"
      "point. The output's frame is phenorig's table frame: z up the axis, z = 0 at the pot rim, the camera on -y.");
  c->callback([a, exit_code] { *exit_code = Run(*a); });
}

}  // namespace phenorig::app

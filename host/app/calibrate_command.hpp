// `phenorig calibrate --scan DIR --board 9x6:20 --out calibration.toml`: the camera's intrinsics,
// lens distortion and camera-to-table transform from a scan of a chessboard on the turntable
// (recon/calibration.hpp), written as the calibration file a rig file names.
#pragma once
#include <CLI/CLI.hpp>

namespace phenorig::app {

void AddCalibrateCommand(CLI::App& app, int* exit_code);

}  // namespace phenorig::app

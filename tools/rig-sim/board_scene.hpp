// A calibration chessboard lying flat on the turntable, for `phenorig calibrate`: what rig-sim's
// camera shows with --board. The board is ray-traced analytically (a plane), 4x4 supersampled so
// its corners are sharp to a small fraction of a pixel, on the grey table before the backdrop.
#pragma once
#include "camera/sim/sim_gige_camera.hpp"
#include "rig/camera_geometry.hpp"
#include "rig/chessboard.hpp"

namespace phenorig::rigsim {

struct BoardSpec {
  rig::Chessboard board;
  double centre_x_m = 0.03, centre_y_m = 0.02;  // where it lies on the table, off the axis
  double yaw_deg = 20;                          // and turned
};

class BoardScene {
 public:
  BoardScene(const BoardSpec& board, const rig::CameraRig& camera) : board_(board), camera_(camera) {}
  void Fill(const camera::SimImage& image, double table_angle_deg, uint32_t pulse) const;

 private:
  BoardSpec board_;
  rig::CameraRig camera_;
};

}  // namespace phenorig::rigsim

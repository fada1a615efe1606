// A calibration chessboard as phenorig's tools name it: inner corners (as OpenCV counts them)
// and the square's size, written COLSxROWS:SQUARE_MM (e.g. 9x6:20). Shared by `phenorig
// calibrate` and the simulated rig that renders one.
#pragma once
#include <cstdio>
#include <string>

namespace phenorig::rig {

struct Chessboard {
  int inner_cols = 9, inner_rows = 6;
  double square_m = 0.02;
  double height_m = 0;  // the board's face above the pot rim
};

// False if `text` is not COLSxROWS:SQUARE_MM with at least 3x3 corners and a positive square.
inline bool ParseChessboard(const std::string& text, Chessboard& out) {
  int cols = 0, rows = 0;
  double square_mm = 0;
  char x = 0, colon = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c%lf%c", &cols, &x, &rows, &colon, &square_mm, &extra) != 5 || x != 'x' ||
      colon != ':' || cols < 3 || rows < 3 || !(square_mm > 0))
    return false;
  out.inner_cols = cols;
  out.inner_rows = rows;
  out.square_m = square_mm / 1000;
  return true;
}

}  // namespace phenorig::rig

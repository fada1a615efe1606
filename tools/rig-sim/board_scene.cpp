#include "board_scene.hpp"

#include <cmath>

#include "util/parallel.hpp"

namespace phenorig::rigsim {

void BoardScene::Fill(const camera::SimImage& image, double angle_deg, uint32_t) const {
  const rig::Pinhole cam = camera_.intrinsics.Resized(image.width, image.height);
  const Eigen::Isometry3d camera_to_table = camera_.TableToCamera(angle_deg).inverse();
  const Eigen::Vector3d origin = camera_to_table.translation();
  const Eigen::Matrix3d rot = camera_to_table.linear();
  const double yaw = board_.yaw_deg * M_PI / 180, c = std::cos(yaw), s = std::sin(yaw);
  // The board's squares, with a white margin of one square round them.
  const double half_w = 0.5 * (board_.board.inner_cols + 1) * board_.board.square_m, half_h = 0.5 * (board_.board.inner_rows + 1) * board_.board.square_m;
  const double margin = board_.board.square_m;
  ParallelDynamic(static_cast<size_t>(cam.height), 8, [&](size_t r0, size_t r1) {
    for (size_t row = r0; row < r1; ++row) {
      for (int col = 0; col < cam.width; ++col) {
        double sum = 0;
        for (int sy = 0; sy < 4; ++sy) {
          for (int sx = 0; sx < 4; ++sx) {
            const double u = col - 0.375 + 0.25 * sx, v = row - 0.375 + 0.25 * sy;
            const Eigen::Vector3d dir = rot * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
            double value = 20;  // the backdrop
            if (dir.z() < -1e-9) {
              const double t = (board_.board.height_m - origin.z()) / dir.z();
              const Eigen::Vector3d p = origin + t * dir;
              // Into the board's frame: centred, turned by its yaw.
              const double bx = c * (p.x() - board_.centre_x_m) + s * (p.y() - board_.centre_y_m);
              const double by = -s * (p.x() - board_.centre_x_m) + c * (p.y() - board_.centre_y_m);
              if (std::abs(bx) < half_w && std::abs(by) < half_h) {
                const long i = static_cast<long>(std::floor((bx + half_w) / board_.board.square_m));
                const long j = static_cast<long>(std::floor((by + half_h) / board_.board.square_m));
                value = (i + j) % 2 == 0 ? 25 : 235;
              } else if (std::abs(bx) < half_w + margin && std::abs(by) < half_h + margin) {
                value = 235;
              } else if (std::hypot(p.x(), p.y()) < 0.3) {
                value = 140;  // the table top
              }
            }
            sum += value;
          }
        }
        const uint8_t grey = static_cast<uint8_t>(std::lround(sum / 16));
        if (image.rgb) {
          uint8_t* px = image.data + 3 * (row * image.width + col);
          px[0] = px[1] = px[2] = grey;
        } else {
          image.data[row * image.width + col] = grey;
        }
      }
    }
  });
}

}  // namespace phenorig::rigsim

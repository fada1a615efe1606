// A frame that says what it shows, for tests that check each frame against its pulse: the first
// row's first pixels carry the latched table angle (centidegrees, 16 bits) and the pulse number
// (16 bits), big-endian; the rest is a gradient that turns with the table.
#pragma once
#include <cmath>
#include <cstdint>

#include "camera/sim/sim_gige_camera.hpp"

namespace phenorig::rigsim {

inline void DrawTestPattern(const camera::SimImage& im, double angle_deg, uint32_t pulse) {
  const int bpp = im.rgb ? 3 : 1;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const auto v = static_cast<uint8_t>(static_cast<int>(x + angle_deg) & 0xFF);
      for (int c = 0; c < bpp; ++c) im.data[(static_cast<size_t>(y) * im.width + x) * bpp + c] = v;
    }
  const auto cdeg = static_cast<uint16_t>(std::lround(angle_deg * 100) % 36000);
  const uint8_t header[4] = {static_cast<uint8_t>(cdeg >> 8), static_cast<uint8_t>(cdeg), static_cast<uint8_t>(pulse >> 8),
                             static_cast<uint8_t>(pulse)};
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < bpp; ++c) im.data[i * bpp + c] = header[i];
}

}  // namespace phenorig::rigsim

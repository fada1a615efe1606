#include "pixel_convert.hpp"

#include <algorithm>

namespace phenorig::camera {

std::string PixelFormatName(ArvPixelFormat f) {
  switch (f) {
    case ARV_PIXEL_FORMAT_MONO_8: return "Mono8";
    case ARV_PIXEL_FORMAT_RGB_8_PACKED: return "RGB8";
    case ARV_PIXEL_FORMAT_BAYER_RG_8: return "BayerRG8";
    case ARV_PIXEL_FORMAT_BAYER_GR_8: return "BayerGR8";
    case ARV_PIXEL_FORMAT_BAYER_GB_8: return "BayerGB8";
    case ARV_PIXEL_FORMAT_BAYER_BG_8: return "BayerBG8";
    default: return "0x" + [&] { char b[16]; std::snprintf(b, sizeof b, "%08X", static_cast<unsigned>(f)); return std::string(b); }();
  }
}

namespace {

// Bilinear demosaicing. (rx, ry): where the red pixel of the 2x2 tile sits.
std::vector<uint8_t> Demosaic(const uint8_t* raw, int w, int h, int rx, int ry) {
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  auto at = [&](int x, int y) { return static_cast<int>(raw[std::clamp(y, 0, h - 1) * w + std::clamp(x, 0, w - 1)]); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool red_row = (y & 1) == ry, red_col = (x & 1) == rx;
      int r, g, b;
      const int cross = (at(x - 1, y) + at(x + 1, y) + at(x, y - 1) + at(x, y + 1)) / 4;
      const int diag = (at(x - 1, y - 1) + at(x + 1, y - 1) + at(x - 1, y + 1) + at(x + 1, y + 1)) / 4;
      if (red_row && red_col) r = at(x, y), g = cross, b = diag;
      else if (!red_row && !red_col) b = at(x, y), g = cross, r = diag;
      else if (red_row) g = at(x, y), r = (at(x - 1, y) + at(x + 1, y)) / 2, b = (at(x, y - 1) + at(x, y + 1)) / 2;
      else g = at(x, y), b = (at(x - 1, y) + at(x + 1, y)) / 2, r = (at(x, y - 1) + at(x, y + 1)) / 2;
      uint8_t* o = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      o[0] = static_cast<uint8_t>(r), o[1] = static_cast<uint8_t>(g), o[2] = static_cast<uint8_t>(b);
    }
  return rgb;
}

}  // namespace

Result<std::vector<uint8_t>> ToRgb8(ArvPixelFormat f, const uint8_t* data, size_t size, int w, int h) {
  const size_t pixels = static_cast<size_t>(w) * static_cast<size_t>(h);
  const size_t need = f == ARV_PIXEL_FORMAT_RGB_8_PACKED ? 3 * pixels : pixels;
  if (data == nullptr || w <= 0 || h <= 0 || size < need)
    return Fail(ErrorCode::kProtocol, "frame of " + std::to_string(size) + " bytes is too small for " + std::to_string(w) +
                                          " x " + std::to_string(h) + " " + PixelFormatName(f));
  switch (f) {
    case ARV_PIXEL_FORMAT_RGB_8_PACKED: return std::vector<uint8_t>(data, data + need);
    case ARV_PIXEL_FORMAT_MONO_8: {
      std::vector<uint8_t> rgb(pixels * 3);
      for (size_t i = 0; i < pixels; ++i) rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = data[i];
      return rgb;
    }
    case ARV_PIXEL_FORMAT_BAYER_RG_8: return Demosaic(data, w, h, 0, 0);
    case ARV_PIXEL_FORMAT_BAYER_GR_8: return Demosaic(data, w, h, 1, 0);
    default: break;
  }
  if (f == ARV_PIXEL_FORMAT_BAYER_GB_8) return Demosaic(data, w, h, 0, 1);
  if (f == ARV_PIXEL_FORMAT_BAYER_BG_8) return Demosaic(data, w, h, 1, 1);
  return Fail(ErrorCode::kProtocol, "pixel format " + PixelFormatName(f) + " is not supported (use Mono8, RGB8 or Bayer 8-bit)");
}

}  // namespace phenorig::camera

#include "colour.hpp"

#include <algorithm>
#include <cmath>

namespace phenorig::traits {

std::array<double, 3> RgbToHsv(const std::array<uint8_t, 3>& c) {
  const double r = c[0] / 255.0, g = c[1] / 255.0, b = c[2] / 255.0;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
  double h = 0;
  if (d > 0) {
    if (mx == r) h = std::fmod((g - b) / d, 6.0);
    else if (mx == g) h = (b - r) / d + 2;
    else h = (r - g) / d + 4;
    h /= 6;
    if (h < 0) h += 1;
  }
  return {h, mx > 0 ? d / mx : 0, mx};
}

std::array<double, 3> RgbToHsi(const std::array<uint8_t, 3>& c) {
  const double r = c[0] / 255.0, g = c[1] / 255.0, b = c[2] / 255.0;
  const double sum = r + g + b;
  const double i = sum / 3;
  const double s = sum > 0 ? 1 - 3 * std::min({r, g, b}) / sum : 0;
  const double num = 0.5 * ((r - g) + (r - b));
  const double den = std::sqrt((r - g) * (r - g) + (r - b) * (g - b));
  double h = 0;
  if (den > 1e-12) {
    const double theta = std::acos(std::clamp(num / den, -1.0, 1.0));
    h = (b > g ? 2 * M_PI - theta : theta) / (2 * M_PI);
  }
  return {h, s, i};
}

std::array<double, 3> ToSpace(const std::array<uint8_t, 3>& rgb, ColourSpace space) {
  switch (space) {
    case ColourSpace::kRgb: return {rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0};
    case ColourSpace::kHsv: return RgbToHsv(rgb);
    case ColourSpace::kHsi: return RgbToHsi(rgb);
  }
  return {0, 0, 0};
}

Result<ColourSpace> ParseColourSpace(const std::string& name) {
  if (name == "rgb") return ColourSpace::kRgb;
  if (name == "hsv") return ColourSpace::kHsv;
  if (name == "hsi") return ColourSpace::kHsi;
  return Fail(ErrorCode::kInvalidArgument, "colour space must be rgb, hsv or hsi, not '" + name + "'");
}

namespace {
Result<void> NeedColour(const Cloud& cloud) {
  if (!cloud.has_rgb()) return Fail(ErrorCode::kInvalidArgument, "the cloud has no colour (red, green, blue) to threshold");
  return {};
}
}  // namespace

Result<std::vector<bool>> InColourRange(const Cloud& cloud, const ColourRange& range) {
  if (auto ok = NeedColour(cloud); !ok) return tl::unexpected(ok.error());
  const bool hue_first = range.space != ColourSpace::kRgb;
  std::vector<bool> in(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto v = ToSpace(cloud.rgb[i], range.space);
    bool ok = true;
    for (int c = 0; c < 3 && ok; ++c) {
      const bool wraps = c == 0 && hue_first && range.lo[0] > range.hi[0];
      ok = wraps ? (v[0] >= range.lo[0] || v[0] <= range.hi[0]) : (v[c] >= range.lo[c] && v[c] <= range.hi[c]);
    }
    in[i] = ok;
  }
  return in;
}

Result<std::vector<bool>> NearColour(const Cloud& cloud, const std::array<uint8_t, 3>& reference, ColourSpace space,
                                     const std::array<double, 3>& deviation) {
  if (auto ok = NeedColour(cloud); !ok) return tl::unexpected(ok.error());
  const auto ref = ToSpace(reference, space);
  std::vector<bool> near(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto v = ToSpace(cloud.rgb[i], space);
    bool ok = true;
    for (int c = 0; c < 3 && ok; ++c) {
      double d = std::abs(v[c] - ref[c]);
      if (c == 0 && space != ColourSpace::kRgb) d = std::min(d, 1 - d);  // hue is an angle
      ok = d <= deviation[c];
    }
    near[i] = ok;
  }
  return near;
}

Result<std::vector<bool>> ExcessGreenAbove(const Cloud& cloud, double threshold) {
  if (auto ok = NeedColour(cloud); !ok) return tl::unexpected(ok.error());
  std::vector<bool> green(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& c = cloud.rgb[i];
    const double sum = c[0] + c[1] + c[2];
    green[i] = sum > 0 && (2.0 * c[1] - c[0] - c[2]) / sum > threshold;
  }
  return green;
}

}  // namespace phenorig::traits

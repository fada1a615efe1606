// Colour thresholds (Herrero-Huerta et al. 2020; Li et al. 2025): keep or drop points by ranges in RGB, HSV or HSI, or by
// their deviation from a reference colour. All channels are scaled to [0, 1] (RGB as value / 255,
// hue as a fraction of a turn), the convention of MATLAB's rgb2hsv that the soybean paper used.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

enum class ColourSpace { kRgb, kHsv, kHsi };

std::array<double, 3> RgbToHsv(const std::array<uint8_t, 3>& rgb);
std::array<double, 3> RgbToHsi(const std::array<uint8_t, 3>& rgb);
std::array<double, 3> ToSpace(const std::array<uint8_t, 3>& rgb, ColourSpace space);
Result<ColourSpace> ParseColourSpace(const std::string& name);

// Per-channel closed ranges in [0, 1]. A hue range with lo > hi wraps through red (0.9 to 0.1).
struct ColourRange {
  ColourSpace space = ColourSpace::kRgb;
  std::array<double, 3> lo = {0, 0, 0};
  std::array<double, 3> hi = {1, 1, 1};
};
// True for points whose colour is inside the range on every channel.
Result<std::vector<bool>> InColourRange(const Cloud& cloud, const ColourRange& range);

// True for points within `deviation` of `reference` on every channel (hue compared round the
// circle). The soybean paper removes its reference object with HSV deviations of 0.2.
Result<std::vector<bool>> NearColour(const Cloud& cloud, const std::array<uint8_t, 3>& reference, ColourSpace space,
                                     const std::array<double, 3>& deviation);

// Excess green ExG = 2g - r - b on chromatic coordinates (r = R / (R + G + B), ...), the usual
// vegetation index (Woebbecke et al. 1995): above about 0 for leaves and stems, below for soil,
// pots, grey tables and red reference objects.
Result<std::vector<bool>> ExcessGreenAbove(const Cloud& cloud, double threshold);

}  // namespace phenorig::traits

// Per-pixel classes for carving, by colour: the plant (green: excess green), the reference object
// (near its colour), background (the backdrop and the table: low saturation, or near the backdrop's
// hue) and unknown (anything else, e.g. the pot and soil). Only background carves: a voxel behind
// the pot in one view must survive that view, or the pot would cut the reference object away.
#pragma once
#include <opencv2/core.hpp>

#include <array>

#include "rig/reference_object.hpp"

namespace phenorig::recon {

enum PixelClass : uint8_t { kBackground = 0, kPlant = 1, kReference = 2, kUnknown = 3 };

struct SegmentationOptions {
  double excess_green_min = 0.08;       // (2g - r - b) / (r + g + b)
  // Real plants are not all leaf-green: glaucous stems, yellowing pods and leaves, yellow flowers
  // have little excess green and a saturation the grey table shares (0.1-0.2), and were taken for
  // background and carved. A pixel of a yellow-to-cyan hue that is saturated and bright enough
  // for noise not to make it is plant. (The backdrop's blue and the soil's and pot's browns lie
  // outside the hues; the grey table's saturation under 0.1.)
  double pale_plant_hue_min_deg = 50, pale_plant_hue_max_deg = 190;
  double pale_plant_saturation_min = 0.10;
  double pale_plant_value_min = 0.12;
  std::array<double, 3> reference_rgb = rig::ReferenceObject::kDefaultRgb;
  double reference_distance_max = 70;   // Euclidean RGB distance, after brightness normalisation
  double background_saturation_max = 0.22;
  double backdrop_hue_deg = 228;        // the blue-grey cloth behind the table
  double backdrop_hue_tolerance_deg = 30;
  double dark_value_max = 0.08;         // near-black pixels are background (a dark backdrop)
};

// rgb: CV_8UC3 in RGB order. Returns CV_8UC1 of PixelClass.
cv::Mat ClassifyPixels(const cv::Mat& rgb, const SegmentationOptions& options);

}  // namespace phenorig::recon

#include "silhouette.hpp"

#include <algorithm>
#include <cmath>

namespace phenorig::recon {

cv::Mat ClassifyPixels(const cv::Mat& rgb, const SegmentationOptions& o) {
  CV_Assert(rgb.type() == CV_8UC3);
  cv::Mat out(rgb.rows, rgb.cols, CV_8UC1);
  const double ref_sum = o.reference_rgb[0] + o.reference_rgb[1] + o.reference_rgb[2];
  for (int y = 0; y < rgb.rows; ++y) {
    const uint8_t* p = rgb.ptr<uint8_t>(y);
    uint8_t* q = out.ptr<uint8_t>(y);
    for (int x = 0; x < rgb.cols; ++x, p += 3) {
      const double r = p[0], g = p[1], b = p[2];
      const double sum = r + g + b;
      const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
      const double value = mx / 255, saturation = mx > 0 ? (mx - mn) / mx : 0;
      uint8_t c = kUnknown;
      const double d = mx - mn;
      double hue = 0;  // degrees, HSV
      if (d > 0) {
        if (mx == r) hue = 60 * std::fmod((g - b) / d + 6, 6);
        else if (mx == g) hue = 60 * ((b - r) / d + 2);
        else hue = 60 * ((r - g) / d + 4);
      }
      if (value < o.dark_value_max) {
        c = kBackground;
      } else if (sum > 0 && (2 * g - r - b) / sum > o.excess_green_min) {
        c = kPlant;
      } else if (hue >= o.pale_plant_hue_min_deg && hue <= o.pale_plant_hue_max_deg && saturation >= o.pale_plant_saturation_min &&
                 value >= o.pale_plant_value_min) {
        c = kPlant;  // a pale plant colour: a glaucous stem, pods and leaves yellowing, flowers
      } else {
        // Compare chromaticity with the reference: shading scales all three channels alike.
        const double k = ref_sum / std::max(sum, 1.0);
        const double dr = r * k - o.reference_rgb[0], dg = g * k - o.reference_rgb[1], db = b * k - o.reference_rgb[2];
        if (std::sqrt(dr * dr + dg * dg + db * db) < o.reference_distance_max && saturation > 0.4) {
          c = kReference;
        } else if (saturation < o.background_saturation_max) {
          c = kBackground;
        } else {
          double dh = std::abs(hue - o.backdrop_hue_deg);
          dh = std::min(dh, 360 - dh);
          if (dh < o.backdrop_hue_tolerance_deg) c = kBackground;
        }
      }
      q[x] = c;
    }
  }
  return out;
}

}  // namespace phenorig::recon

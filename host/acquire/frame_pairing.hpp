// Which frame did which trigger pulse expose? The controller logs each pulse with its own clock;
// the camera stamps each frame with another. The two clocks differ by an offset and (on the
// simulated rig, whose controller runs on virtual time) a rate, so the pairing fits both from the
// data: it anchors the first and last frames to every candidate pair of pulses, predicts every
// frame's pulse time, and keeps the anchoring that explains the most frames best. A frame that
// fits no pulse is extra; a pulse no frame fits is missing, and its angle is shot again.
#pragma once
#include <optional>
#include <vector>

namespace phenorig::acquire {

struct Pairing {
  std::vector<int> frame_of_pulse;  // per pulse: the frame index, or -1 when missing
  std::vector<int> extra_frames;    // frames that fit no pulse
  double clock_rate = 1;            // camera seconds per controller second
  double worst_residual_s = 0;      // largest |predicted - actual| among paired frames
};

// frame_times_s and pulse_times_s in arrival order, each on its own clock, in seconds.
//
// When the first or last frame is missing, a regular plan fits equally well shifted by one pulse;
// first_pulse_hint_s breaks the tie: roughly when (on the camera's clock) the first pulse fired,
// as the host estimates it from its own arrival times (good to a fraction of a trigger period).
Pairing PairFrames(const std::vector<double>& frame_times_s, const std::vector<double>& pulse_times_s,
                   std::optional<double> first_pulse_hint_s = std::nullopt);

}  // namespace phenorig::acquire

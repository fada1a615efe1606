// Pairing frames with trigger pulses across two clocks (host/acquire/frame_pairing.hpp).
#include <gtest/gtest.h>

#include "acquire/frame_pairing.hpp"

namespace phenorig::acquire {
namespace {

// 36 pulses 1.389 s apart (a 50 s turn) on the controller's clock; frames on a camera clock that
// runs `rate` times as fast with an offset and a transfer delay that jitters by +-40 ms.
struct Turn {
  std::vector<double> pulses, frames;
  std::vector<int> frame_pulse;  // truth: which pulse each frame belongs to
};

Turn MakeTurn(double rate, double offset, const std::vector<int>& dropped, const std::vector<double>& extra_at = {}) {
  Turn t;
  for (int k = 0; k < 36; ++k) t.pulses.push_back(12.0 + k * 50.0 / 36);
  for (int k = 0; k < 36; ++k) {
    if (std::find(dropped.begin(), dropped.end(), k) != dropped.end()) continue;
    const double jitter = 0.04 * ((k * 7919) % 11 - 5) / 5.0;
    t.frames.push_back(offset + rate * t.pulses[k] + 0.2 + jitter);
    t.frame_pulse.push_back(k);
  }
  for (double x : extra_at) {
    const auto it = std::lower_bound(t.frames.begin(), t.frames.end(), x);
    t.frame_pulse.insert(t.frame_pulse.begin() + (it - t.frames.begin()), -1);
    t.frames.insert(it, x);
  }
  return t;
}

void ExpectPairing(const Turn& t, const Pairing& p) {
  ASSERT_EQ(p.frame_of_pulse.size(), t.pulses.size());
  for (size_t i = 0; i < t.frames.size(); ++i) {
    if (t.frame_pulse[i] < 0) {
      EXPECT_NE(std::find(p.extra_frames.begin(), p.extra_frames.end(), static_cast<int>(i)), p.extra_frames.end())
          << "frame " << i << " is extra";
    } else {
      EXPECT_EQ(p.frame_of_pulse[t.frame_pulse[i]], static_cast<int>(i)) << "frame " << i;
    }
  }
}

TEST(FramePairing, EveryFrameOnARealClock) {
  const Turn t = MakeTurn(1.0, 1.7e9, {});
  const Pairing p = PairFrames(t.frames, t.pulses);
  ExpectPairing(t, p);
  EXPECT_TRUE(p.extra_frames.empty());
  EXPECT_NEAR(p.clock_rate, 1.0, 0.005);
  EXPECT_LT(p.worst_residual_s, 0.09);  // the +-40 ms jitter, less what the fit absorbs
}

TEST(FramePairing, MissingFramesAnywhereIncludingTheEnds) {
  for (const std::vector<int>& dropped : {std::vector<int>{4}, {0}, {35}, {0, 1, 17, 35}}) {
    const Turn t = MakeTurn(1.0, 500.0, dropped);
    // Without the first (or last) frame a regular plan fits shifted by one pulse just as well:
    // the host's estimate of the first pulse's time, here 300 ms off, settles it.
    const Pairing p = PairFrames(t.frames, t.pulses, 500.0 + 12.0 + 0.3);
    ExpectPairing(t, p);
    for (int k : dropped) EXPECT_EQ(p.frame_of_pulse[k], -1) << "pulse " << k << " had no frame";
  }
}

TEST(FramePairing, FitsTheRateOfAVirtualClock) {
  // The simulated controller runs on virtual time: at 10x, camera seconds are a tenth as long.
  const Turn t = MakeTurn(0.1, 3.0, {9});
  const Pairing p = PairFrames(t.frames, t.pulses);
  // With a 0.1 rate the 40 ms jitter is ten times larger on the controller's scale: still inside
  // 40% of the 139 ms camera-side period.
  ExpectPairing(t, p);
  EXPECT_NEAR(p.clock_rate, 0.1, 0.002);
}

TEST(FramePairing, AnExtraFrameFitsNoPulse) {
  const Turn t = MakeTurn(1.0, 0.0, {}, {12.0 + 0.2 + 10.5 * 50 / 36});  // halfway between pulses 10 and 11
  const Pairing p = PairFrames(t.frames, t.pulses);
  ExpectPairing(t, p);
  EXPECT_EQ(p.extra_frames.size(), 1u);
}

TEST(FramePairing, NoFramesMeansEveryPulseIsMissing) {
  const Pairing p = PairFrames({}, {1.0, 2.0, 3.0});
  EXPECT_EQ(p.frame_of_pulse, (std::vector<int>{-1, -1, -1}));
}

}  // namespace
}  // namespace phenorig::acquire

#include "frame_pairing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace phenorig::acquire {
namespace {

// Frames match pulses in order; a frame matches the pulse whose predicted time is within 40% of
// the shortest gap between pulses (trigger jitter and transfer delay should be far smaller).
struct Fit {
  Pairing pairing;
  int matched = 0;
  double residual_sum = 0;
};

Fit Evaluate(const std::vector<double>& f, const std::vector<double>& p, double rate, double offset, double tolerance) {
  Fit fit;
  fit.pairing.frame_of_pulse.assign(p.size(), -1);
  fit.pairing.clock_rate = rate;
  size_t j = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const double t = (f[i] - offset) / rate;  // the frame's time on the controller's clock
    while (j < p.size() && p[j] < t - tolerance) ++j;
    if (j < p.size() && std::abs(p[j] - t) <= tolerance && fit.pairing.frame_of_pulse[j] < 0) {
      fit.pairing.frame_of_pulse[j] = static_cast<int>(i);
      const double r = std::abs(p[j] - t) * rate;
      fit.residual_sum += r;
      fit.pairing.worst_residual_s = std::max(fit.pairing.worst_residual_s, r);
      ++fit.matched;
      ++j;
    } else {
      fit.pairing.extra_frames.push_back(static_cast<int>(i));
    }
  }
  return fit;
}

}  // namespace

Pairing PairFrames(const std::vector<double>& f, const std::vector<double>& p, std::optional<double> hint) {
  Pairing none;
  none.frame_of_pulse.assign(p.size(), -1);
  for (size_t i = 0; i < f.size(); ++i) none.extra_frames.push_back(static_cast<int>(i));
  if (f.empty() || p.empty()) return none;
  double min_gap = std::numeric_limits<double>::infinity();
  for (size_t j = 1; j < p.size(); ++j) min_gap = std::min(min_gap, p[j] - p[j - 1]);
  const double tolerance = std::isfinite(min_gap) ? 0.4 * min_gap : 1.0;

  Fit best;
  best.pairing = none;
  double best_hint_miss = 0;
  // More frames explained wins; then, where a hint is given and two fits place the first pulse
  // more than half a period apart, the one nearer the hint; then the smaller residual.
  auto consider = [&](double rate, double offset) {
    if (!(rate > 0)) return;
    Fit fit = Evaluate(f, p, rate, offset, tolerance);
    const double hint_miss = hint ? std::abs(offset + rate * p[0] - *hint) : 0;
    bool better = fit.matched > best.matched;
    if (fit.matched == best.matched) {
      if (hint && std::abs(hint_miss - best_hint_miss) > 0.5 * min_gap * rate) better = hint_miss < best_hint_miss;
      else better = fit.residual_sum < best.residual_sum;
    }
    if (better) {
      best = fit;
      best_hint_miss = hint_miss;
    }
  };
  if (f.size() == 1 || p.size() == 1) {
    for (double pj : p) consider(1.0, f[0] - pj);
    return best.pairing;
  }
  // Anchor a first frame to pulse a and a last frame to pulse b > a: that fixes rate and offset.
  // The second and second-to-last frames serve as anchors too, in case an end frame is extra.
  // Anchors stay near the ends: missing frames number N - M (plus a few), so the first frame's
  // pulse is among the first N - M + 1, and likewise at the end.
  const size_t n = p.size(), m = f.size();
  const size_t reach = std::min(n, std::max<size_t>(8, n > m ? n - m + 3 : 3));
  const std::pair<size_t, size_t> anchors[] = {{0, m - 1}, {1, m - 1}, {0, m - 2}};
  for (auto [fa, fb] : anchors) {
    if (fb <= fa) continue;
    for (size_t a = 0; a < reach; ++a)
      for (size_t b = std::max(a + 1, n - reach); b < n; ++b) {
        const double rate = (f[fb] - f[fa]) / (p[b] - p[a]);
        consider(rate, f[fa] - rate * p[a]);
      }
  }
  // Refit rate and offset to every paired frame (least squares), so the jitter of the two anchor
  // frames does not bend the fit, and pair again.
  double sp = 0, sf = 0, spp = 0, spf = 0;
  int k = 0;
  for (size_t j = 0; j < n; ++j)
    if (const int i = best.pairing.frame_of_pulse[j]; i >= 0) {
      sp += p[j], sf += f[i], spp += p[j] * p[j], spf += p[j] * f[i];
      ++k;
    }
  if (k >= 2 && k * spp - sp * sp > 0) {
    const double rate = (k * spf - sp * sf) / (k * spp - sp * sp);
    const Fit refit = Evaluate(f, p, rate, (sf - rate * sp) / k, tolerance);
    if (refit.matched >= best.matched) return refit.pairing;
  }
  return best.pairing;
}

}  // namespace phenorig::acquire

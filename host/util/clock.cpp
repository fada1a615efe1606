#include "clock.hpp"

#include <atomic>
#include <chrono>

namespace phenorig {

namespace {
// Set once at start-up, before threads read it; atomics keep a late reader from a torn value.
std::atomic<double> g_start{0}, g_scale{1}, g_origin{0};
std::atomic<bool> g_scaled{false};
}  // namespace

double WallSeconds() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

double NowSeconds() {
  const double wall = WallSeconds();
  if (!g_scaled.load()) return wall;
  return g_start.load() + (wall - g_origin.load()) * g_scale.load();
}

void SetScaledClock(double start, double scale, double origin) {
  g_start = start, g_scale = scale, g_origin = origin;
  g_scaled = true;
}

double ClockScale() { return g_scaled.load() ? g_scale.load() : 1.0; }

}  // namespace phenorig

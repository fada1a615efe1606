// The time the host lives in: the wall clock, or, for a simulated season, a clock that runs
// `scale` times as fast as the wall clock from a virtual `start` at a real moment `origin`.
// Everything that stamps or schedules (scan times, schedule slots, climate samples, thermal time)
// asks Now(), so a season of weekly scans passes in minutes, with every stamp in its own time.
#pragma once
#include <ctime>

namespace phenorig {

// The wall clock: seconds since the Unix epoch, UTC, with the fraction.
double WallSeconds();
// Seconds since the Unix epoch, UTC, with the fraction: the wall clock's, or the scaled clock's.
double NowSeconds();
inline std::time_t Now() { return static_cast<std::time_t>(NowSeconds()); }

// From here on the process's clock reads `start` at the real Unix time `origin` and runs `scale`
// times as fast (scale 1 and start == origin: the wall clock).
void SetScaledClock(double start, double scale, double origin);
double ClockScale();
// A wait of `seconds` on the clock, in real seconds.
inline double RealSeconds(double seconds) { return seconds / ClockScale(); }

}  // namespace phenorig

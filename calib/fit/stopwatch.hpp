// Wall-clock seconds for the fit's timings (stage wall_s, iteration elapsed_s, progress lines):
// std::chrono::steady_clock, so a clock change during a long fit does not move them.
#pragma once

#include <chrono>

namespace calib::fit {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace calib::fit

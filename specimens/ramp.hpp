// The smooth start-up ramp of the quasi-static tests (fe::smooth_ramp: v (1 - cos(pi t / tr)) / 2
// up to tr, then v) as the displacement and the acceleration it gives. Internal to specimens/.
#pragma once

#include <cmath>
#include <numbers>

namespace calib::specimens {

// Displacement of fe::smooth_ramp(v, tr) at time t: the integral of v (1 - cos(pi t / tr)) / 2.
inline double ramp_displacement(double v, double tr, double t) {
  if (t <= 0) return 0.0;
  if (!(tr > 0)) return v * t;
  if (t < tr)
    return v * (0.5 * t - tr / (2 * std::numbers::pi) * std::sin(std::numbers::pi * t / tr));
  return v * (t - 0.5 * tr);
}

// Acceleration of fe::smooth_ramp(v, tr) at time t: d/dt of v (1 - cos(pi t / tr)) / 2.
inline double ramp_acceleration(double v, double tr, double t) {
  if (!(tr > 0) || t <= 0 || t >= tr) return 0.0;
  return v * std::numbers::pi / (2 * tr) * std::sin(std::numbers::pi * t / tr);
}

}  // namespace calib::specimens

// Cord scaling for a coarser mesh, [KM07] section 8, Eq. 6:
//   beta = (dy / fz)_coarse / (dy / fz)_fine,  area_coarse = beta * area_fine,
//   diameter_coarse = sqrt(beta) * diameter_fine,  E unchanged,
// so the cord stiffness per unit of reinforced section stays the same. The paper's numbers:
// (dy/fz)_fine = 9.365 mm^2, (dy/fz)_coarse = 28.572 mm^2 -> beta = 3.047 (the quotient is
// 3.0509; the paper prints 3.047), diameter 1.95 -> 3.4 mm.
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace calib::fit {

struct CordScaling {
  double beta = 1.0;
  double area_fine = 0.0, area_coarse = 0.0;            // mm^2
  double diameter_fine = 0.0, diameter_coarse = 0.0;    // mm, of a circular cord of that area
  double E = 0.0;                                       // MPa, unchanged
  double stiffness_fine = 0.0, stiffness_coarse = 0.0;  // E * A, N
};

inline CordScaling scale_cords(double dyfz_fine, double dyfz_coarse, double area = 3.0,
                               double E = 250.0) {
  if (!(dyfz_fine > 0.0) || !(dyfz_coarse > 0.0) || !(area > 0.0) || !(E > 0.0))
    throw std::invalid_argument("scale-cords: --fine, --coarse, --area and --E must all be > 0");
  CordScaling s;
  s.beta = dyfz_coarse / dyfz_fine;
  s.area_fine = area;
  s.area_coarse = s.beta * area;
  s.diameter_fine = std::sqrt(4.0 * area / std::numbers::pi);
  s.diameter_coarse = std::sqrt(s.beta) * s.diameter_fine;
  s.E = E;
  s.stiffness_fine = E * area;
  s.stiffness_coarse = E * s.area_coarse;
  return s;
}

}  // namespace calib::fit

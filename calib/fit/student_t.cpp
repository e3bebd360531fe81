#include "calib/fit/student_t.hpp"

#include <cmath>
#include <limits>

namespace calib::fit {

double student_t975(int dof) {
  static const double table[] = {12.706, 4.303, 3.182, 2.776, 2.571,
                                 2.447,  2.365, 2.306, 2.262, 2.228};
  if (dof <= 0) return std::numeric_limits<double>::quiet_NaN();
  if (dof <= 10) return table[dof - 1];
  // Cornish-Fisher expansion about the normal quantile (error < 1e-3 for dof > 10).
  const double z = 1.959963984540054, v = dof;
  return z + (z * z * z + z) / (4 * v) +
         (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * v * v);
}

}  // namespace calib::fit

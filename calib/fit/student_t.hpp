// The 97.5 % quantile of Student's t distribution, for the 95 % confidence intervals of the
// identifiability analysis (identifiability.hpp): tabulated for 1-10 degrees of freedom, the
// Cornish-Fisher expansion about the normal quantile above (error < 1e-3).
//
// Example:
//   student_t975(3);     // 3.182
//   student_t975(100);   // 1.984
#pragma once

namespace calib::fit {

// NaN for dof <= 0.
double student_t975(int dof);

}  // namespace calib::fit

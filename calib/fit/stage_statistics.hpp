// What a stage reports at its solution: each experiment's fitted curve with its rms, R^2 and
// weighted cost, the identifiability of the free parameters (identifiability.hpp) from the
// Jacobian there, and the Evaluator's counters (failed points, simulations, FE steps). All from
// cached runs when the solver has just evaluated the point.
//
// Example (calibrate.cpp):
//   finish_stage(st, ev, lo.z);   // st.fits, st.ident, st.failed_points, ...
#pragma once

#include "calib/fit/evaluator.hpp"

#include <vector>

namespace calib::fit {

// Fitted curves, per-experiment statistics and identifiability at the stage's solution z.
void finish_stage(StageResult& st, Evaluator& ev, const std::vector<double>& z);

}  // namespace calib::fit

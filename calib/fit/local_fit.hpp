// The local phase of a stage: bounded Levenberg-Marquardt (Ceres trust region, DENSE_QR) on the
// Evaluator's residual blocks from a start z0, with the fit's own stopping tests on top of
// Ceres's tolerances - the noise floor of an FE objective and the Bates-Watts relative offset
// (OptimizerOptions::relative_offset, definition.hpp) - and restarts from the last point with a
// Jacobian when an accepted step lands where none can be computed.
//
// Example:
//   LocalOutcome lo = local_fit(ev, z, stage.optimizer, 1e4, 25, {});
//   if (lo.converged) table = ev.table_at(lo.z);
#pragma once

#include "calib/fit/evaluator.hpp"

#include <ceres/iteration_callback.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace calib::fit {

struct LocalOutcome {
  std::vector<double> z;
  double initial_cost = 0.0, cost = 0.0, radius = 0.0;
  int iterations = 0;
  int jacobian_restarts = 0;  // solves restarted after an accepted point without a Jacobian
  double relative_offset = std::numeric_limits<double>::quiet_NaN();  // at the last iteration
  bool converged = false, aborted = false, failed = false;
  std::string message;
};

// Called after every iteration with the summary (iteration numbers continue across restarts)
// and the current accepted point; returning false aborts the solve.
using IterationObserver =
    std::function<bool(const ceres::IterationSummary&, const std::vector<double>&)>;

// Bates-Watts relative offset at z (OptimizerOptions::relative_offset): sqrt(p_GN (n - p) / (p C))
// with p_GN = |J J^+ r|^2 / 2 the Gauss-Newton model's decrease and C = |r|^2 / 2 (then
// |Q2' r|^2 = 2 (C - p_GN)). NaN where it cannot be formed.
double relative_offset(Evaluator& ev, const std::vector<double>& z);

// Levenberg-Marquardt from z0 with trust-region radius radius0 for at most max_iterations.
// on_iter may be empty.
LocalOutcome local_fit(Evaluator& ev, std::vector<double> z0, const OptimizerOptions& o,
                       double radius0, int max_iterations, const IterationObserver& on_iter);

}  // namespace calib::fit

// Rate-dependent fits at the material point, no finite elements: a split rubber law of the open
// material contract (models/rubber_law.hpp: "split" Mooney-Rivlin or "yeoh") with Prony terms
// on its isochoric stress (models/prony.hpp, docs/theory.md 1.9) fitted to measured histories.
// Each curve is a measured (time, stretch, nominal stress) history of a uniaxial test (a
// loading-unloading cycle, a step-and-hold relaxation); the incompressible material point of
// models/viscoelastic_point.hpp is driven through the measured (time, stretch) samples and its
// nominal stress is compared with the measured one at every sample.
//
// Parameters are rows of the one parameter table (parameters.hpp): the law's constants and
// prony_g<i>, prony_tau<i>_ms. The optimiser works on z = value / scale for the constants and
// the relative moduli g_i, and on z = ln(tau_i / 1 ms) for the relaxation times, so a unit step
// in z is a fixed ratio of tau whatever its magnitude (taus spread over four decades). The
// Jacobian is exact (ceres::Jet through the law and the Prony update). nu does not enter the
// incompressible point and must stay fixed, as must the cord and density rows.
//
// Residual of point k of curve c: weight_c (P_model(t_k) - P_k) / norm_c (norm_c: the curve's
// max |P| when the definition normalises, 1 MPa otherwise), for its first `fitted` points.
//
// Example:
//   HistoryCurve c{.label = "step", .time_ms = t, .stretch = l, .stress = P};
//   ParameterTable start = ParameterTable::defaults(models::RubberForm{2}, 2);   // yeoh
//   start.at("C10").free = true;  ...
//   HistoryFitResult r = fit_histories({c}, base_material, start, HistoryFitOptions{});
#pragma once

#include "calib/fit/identifiability.hpp"
#include "calib/fit/parameters.hpp"
#include "models/material_set.hpp"

#include <algorithm>
#include <cstddef>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

namespace calib::fit {

struct HistoryCurve {
  std::string label;                     // file name, for messages and reports
  std::string kind;                      // "loading_unloading" or "relaxation"
  std::string group;                     // plot group ("0.01 /s", "relaxation")
  std::vector<double> time_ms, stretch;  // the driving history (ms, -)
  std::vector<double> stress;            // measured nominal stress, MPa
  std::vector<std::size_t> lines;        // source line of every point (reports)
  double weight = 1.0;
  double norm = 1.0;  // MPa, divides the residuals
  // The leading points that enter the residuals; the rest of the history is still integrated
  // and predicted (reports), not fitted (history_definition.hpp: "slack_below").
  std::size_t fitted = std::numeric_limits<std::size_t>::max();
  std::size_t fitted_points() const { return std::min(fitted, stress.size()); }
};

struct HistoryFitOptions {
  int max_iterations = 200;
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;
  int substeps = 1;  // splits every interval of the history (viscoelastic_point.hpp)
  int threads = 1;   // Ceres residual evaluation threads (curves in parallel)
  std::ostream* progress = nullptr;  // one line per iteration (stderr in the CLI), or none
};

struct CurveStatistics {
  double r2 = 0.0;         // coefficient of determination
  double rms = 0.0;        // MPa
  double max_abs = 0.0;    // MPa, largest |model - measured|
  std::size_t max_at = 0;  // index of that point
};

struct HistoryFitResult {
  ParameterTable table;  // fitted values (the start table's rows, free and fixed)
  models::MaterialSet material;
  std::vector<std::vector<double>> predicted;  // model stress per curve, MPa
  std::vector<CurveStatistics> stats;
  double initial_cost = 0.0, cost = 0.0;
  int iterations = 0;
  bool converged = false;   // Ceres CONVERGENCE
  std::string termination;  // "CONVERGENCE", "NO_CONVERGENCE", ...
  std::string message;      // Ceres' summary message
  std::size_t residuals = 0;
  Identifiability ident;       // of the free rows, from the Jacobian at the solution
  std::vector<bool> at_bound;  // free rows ending on a bound
  // The time discretisation's share of the misfit: the largest change of a predicted stress
  // when every interval is split 4 times more, as a fraction of that curve's peak stress.
  double substep_change = 0.0;
  double seconds = 0.0;
};

// Model nominal stress (MPa) over a curve's history for a material set with its Prony terms.
// Throws std::invalid_argument for a form without an isochoric/volumetric split.
std::vector<double> predict_history(const HistoryCurve& curve, const models::MaterialSet& m,
                                    int substeps = 1);

// Statistics of a prediction against a curve's measured stress, over its fitted points.
CurveStatistics curve_statistics(const HistoryCurve& curve, const std::vector<double>& predicted);

// Fits the free rows of `start` (written over `base`: form, prony_terms and fixed values).
// Throws std::invalid_argument for an inadmissible table (free nu or cord rows, a tau bound
// <= 0, no free rows) or curves without points.
HistoryFitResult fit_histories(const std::vector<HistoryCurve>& curves,
                               const models::MaterialSet& base, const ParameterTable& start,
                               const HistoryFitOptions& options);

}  // namespace calib::fit

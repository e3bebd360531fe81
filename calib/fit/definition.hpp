// Fit definition: the JSON file that says what to fit to what (fits/*.json, fits/README.md).
//
// Schema (every object rejects unknown keys; paths are relative to the definition's folder):
//   {
//     "name": "table1",                          required; output folder fits/out/<name>/ by
//     default "description": "...",                      optional text "output_dir": "out/table1",
//     optional, relative to the definition's folder "material": {"form": "mat027"|"split",
//     "rho0": 1.02e-3, "cord_layers": 4, "cord_nu": 0.3, "prony_terms": 2},
//                                                prony_terms: rows prony_g<i>, prony_tau<i>_ms
//                                                (models/prony.hpp; split and yeoh only)
//                                                optional base MaterialSet (values not fitted)
//     "parameters": {                            rows of the parameter table (parameters.hpp);
//       "A1": {"value": 0.0, "lower": -5, "upper": 20, "free": true, "scale": 1, "unit": "MPa"},
//       ...                                      omitted rows/keys keep the defaults ([KM07] Table
//       1)
//     },
//     "experiments": [ {
//       "name": "tension_y",                     required, unique
//       "csv": "../experiments/tyre_synthetic/tension_y.csv",   required (calib/io/csv.hpp)
//       "x": ["strain"], "y": ["stress"],        columns to read (names or quantities); default
//                                                stretch|strain / stress
//       "specimen": "tension_y",                 registry name (registry.hpp)
//       "settings": {...},                       specimen settings (registry.hpp, per kind)
//       "range": [0.0, 1.1],                     abscissa window in the CSV's x (internal units),
//                                                optional; points outside are dropped
//       "weight": 1.0,                           multiplies the residuals, default 1
//       "normalize": false,                      divide residuals by max |measured y| (mix stress
//                                                and load curves without hand-made weights)
//       "residual": "absolute" | "relative",     relative: residual_i = (sim_i - y_i) / |y_i|, the
//                                                weighted least squares of a scatter proportional
//                                                to the value (sigma_i = s |y_i|); excludes
//                                                normalize
//       "relative_floor": 1e-3,                  relative only: |y_i| below floor x max |y| is
//                                                replaced by that (the zero point of a curve)
//       "quasi_static": "stop" | "valid_range"   the quasi-static guard of this experiment
//                                                (below); default the top-level key's value
//     } ],
//     "stages": [ {                              optional; default one stage, all experiments,
//                                                the table's free flags
//       "name": "model_A",
//       "experiments": ["tension_y", "compression"],  default all
//       "free": ["A1", "A2"],                    free in this stage (others fixed at their current
//                                                values); default the table's free flags
//       "set": {"A1": 0.0},                      values assigned before the stage
//       "settings": {"cords": "none"},           merged into every experiment's settings
//       "optimizer": {...}                       overrides of the top-level optimizer keys
//     } ],                                       stages run in order, each starts from the last
//     "optimizer": {
//       "max_iterations": 50, "function_tolerance": 1e-8, "gradient_tolerance": 1e-10,
//       "parameter_tolerance": 1e-8, "fd_step": 1e-4 (relative step in scaled parameters),
//       "fd_scheme": "central" | "forward" (2 or 1 runs per Jacobian column),
//       "threads": 0 (OpenMP default), "initial_trust_region_radius": 1e4,
//       "relative_offset": 0.1 (Bates-Watts convergence test, below; 0 off),
//       "global": {"method": "none" | "multistart" | an NLopt derivative-free algorithm name
//                  such as "GN_CRS2_LM", "GN_DIRECT_L", "LN_BOBYQA", "LN_SBPLX",
//                  "starts": 8, "seed": 1, "max_evaluations": 300}
//     },
//     "drucker": {"constrain": false},           true: A1, A2 lower bounds raised to 0, the
//                                                quadrant inside the Drucker-stable cone
//                                                (models/drucker.hpp: C10, C01 >= 0 is stable)
//     "quasi_static": "stop"                     default guard of every experiment (below)
//   }
// Quasi-static guard. A virtual quasi-static test (specimens::simulate) judges its own curve
// (specimens::RunStats::verdict: excess kinetic / internal energy above 2 %, a load drop of
// 2 % from the peak, a static Newton failure) and reports the strain of the first output point
// at which it stopped being quasi-static. At the START of every stage each experiment is run once
// at the stage's start parameters; a measured point at or past that strain is one the model
// cannot fit as a quasi-static response. "stop" (default): the fit refuses, exit 1, naming the
// experiment, the stage and the strain (calib::fit::QuasiStaticError). "valid_range": the stage
// fits only the points before that strain and reports the dropped range as a flag (--json
// "flags" and stages[].quasi_static_dropped, report.md, report.html).
// The point set is fixed for the whole stage: a guard that trips at some parameter values in the
// middle of a trust-region step would otherwise drop residuals from the sum between one trial
// point and the next, and a cost that jumps by whole residuals is neither continuous nor
// differentiable, which breaks Levenberg-Marquardt's model and the finite-difference Jacobian.
// At the stage's solution every experiment is judged again on the points fitted: if the guard
// trips there inside the fitted range, "stop" refuses (exit 1) and "valid_range" flags it (the
// points were fitted; re-run the stage from there, or narrow "range", to drop them).
// A static run whose Newton failed has no curve past that strain: a trial point at which that
// happens inside the fitted range is a failed point (rejected like an inverted element).
// Validation (parse_definition + Calibration's prepare) happens before any simulation and
// throws std::invalid_argument (schema, bounds, unknown specimen/keys) or io::InputError (CSV).
#pragma once

#include "calib/fit/parameters.hpp"
#include "models/material_set.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace calib::fit {

struct GlobalOptions {
  std::string method = "none";  // none | multistart | NLopt algorithm name
  int starts = 8;
  unsigned seed = 1;
  int max_evaluations = 300;
};

struct OptimizerOptions {
  int max_iterations = 50;
  // Tighter than Ceres' defaults, looser than round-off: explicit FE curves carry ~1e-6 relative
  // noise (time step and output sampling change with the parameters).
  double function_tolerance = 1e-8;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  // Relative step of the finite differences. The default suits smooth objectives (closed
  // forms, round-off ~1e-15). An explicit FE curve carries noise ~4e-5 of itself (measured on the
  // prism: forward and backward differences at h = 5e-4 differ by 2e-3 MPa at 58.6 MPa, 45 %
  // strain), and a difference quotient's error is ~noise / h + h: best h ~ sqrt(noise) ~ 6e-3
  // forward, noise^(1/3) ~ 0.03 central. fits/table1.json uses 1e-2 forward: with 1e-3 central
  // (and the plain trust-region step of local_fit.cpp) its rubber stage stopped at cost 0.030,
  // every Levenberg-Marquardt step from A1 -0.016, A2 5.05 going uphill, where 1e-2 reaches the
  // minimum 0.0049.
  double fd_step = 1e-4;
  // Finite-difference columns: central (2 runs a parameter, O(h^2)) or forward (1 run, O(h)):
  // forward halves the simulations of a Jacobian; with fd_step 1e-3 its truncation error is
  // ~1e-3 of the column, far below what Gauss-Newton needs to converge (the residual, not the
  // Jacobian, fixes the minimum), and the confidence intervals move by the same ~0.1 %.
  bool fd_central = true;
  int threads = 0;
  double initial_trust_region_radius = 1e4;
  // Bates & Watts' relative offset convergence criterion (Technometrics 23 (1981) 179-183; the
  // test of R's nls): R = (|Q1' r| / sqrt(p)) / (|Q2' r| / sqrt(n - p)), the part of the residual
  // that the Gauss-Newton step could still remove (Q1: the Jacobian's column space) against the
  // residual's own scatter, i.e. the distance to the least-squares point as a fraction of the
  // radius of the parameters' confidence region. A stage stops as converged when R < this. They
  // advise 0.001 for exact arithmetic; an explicit FE objective jumps by ~1e-3 of the cost when a
  // parameter moves by ~1e-3 (fits/table1.json, stage 3: five trial steps of 0.0014-0.0018 all
  // raised the cost by 1.12-1.17e-3 of itself), which is R ~ 0.2 at n - p = 120, so 0.001 cannot be
  // reached and the trust region is rejected down step after step. 0.1: the parameters are
  // within a tenth of their confidence radius of the least-squares point (A1 in table1: 0.1 x
  // +-8.7 %). Zero-residual problems never trigger it (there |Q1' r| ~ |r|). 0 switches it off.
  double relative_offset = 0.1;
  GlobalOptions global;
};

struct ExperimentDef {
  std::string name;
  std::filesystem::path csv;  // resolved
  std::vector<std::string> x_columns{"stretch", "strain"}, y_columns{"stress"};
  std::string specimen;
  nlohmann::json settings = nlohmann::json::object();
  std::optional<std::pair<double, double>> range;
  double weight = 1.0;
  bool normalize = false;
  // Residual scale per point. absolute: (sim - y) (times weight, / max|y| with normalize): the
  // least squares of a scatter equal at every point. relative: (sim - y) / max(|y|, floor max|y|):
  // the weighted least squares of a scatter proportional to the value, sigma_i = s |y_i|, which is
  // the maximum-likelihood fit under that error model (Seber & Wild, Nonlinear Regression, 2.1.4)
  // and keeps the covariance of the report valid, since the weighted residuals then share one
  // variance. Load cells and extensometers of a rubber test scatter roughly in proportion to the
  // reading over a curve rising 50-fold (compression to 75 %); the synthetic set's noise is
  // exactly that (multiplicative Gaussian, experiments/tyre_synthetic/*.csv.json).
  enum class Residual { absolute, relative };
  Residual residual = Residual::absolute;
  double relative_floor = 1e-3;
  // The quasi-static guard (header): refuse the fit, or fit only the quasi-static range.
  enum class QuasiStatic { stop, valid_range };
  QuasiStatic quasi_static = QuasiStatic::stop;
};

struct StageDef {
  std::string name;
  std::vector<std::string> experiments;          // empty = all
  std::optional<std::vector<std::string>> free;  // empty optional = table's flags
  std::map<std::string, double> set;
  nlohmann::json settings = nlohmann::json::object();
  OptimizerOptions optimizer;  // top-level merged with the stage's overrides
};

struct FitDefinition {
  std::string name, description;
  std::filesystem::path base_dir, output_dir;
  models::MaterialSet material;
  ParameterTable parameters = ParameterTable::defaults();
  std::vector<ExperimentDef> experiments;
  std::vector<StageDef> stages;
  OptimizerOptions optimizer;
  bool drucker_constrain = false;
  nlohmann::json source;  // as read, for the checkpoint's identity check and the report
};

// Parses and validates the schema (not the CSVs: see Calibration). base_dir resolves paths.
FitDefinition parse_definition(const nlohmann::json& j, const std::filesystem::path& base_dir);
// Reads the file (InputError if unreadable / not JSON) and parses it.
FitDefinition load_definition(const std::filesystem::path& file);

// The "material" object and the "parameters" rows as parse_definition reads them, for the
// other definitions that share these keys (history_definition.hpp). Throw
// std::invalid_argument naming `where`.
void parse_material_object(const nlohmann::json& m, models::MaterialSet& material,
                           const std::string& where);
void parse_parameter_rows(const nlohmann::json& ps, ParameterTable& table,
                          const std::string& where);

}  // namespace calib::fit

// The calibration loop: experiments -> residual blocks -> Ceres Levenberg-Marquardt with bounds,
// optional global start (NLopt / multistart), identifiability at the solution, checkpoints.
//
// Residuals. Experiment e with measured points (x_i, y_i) inside its range contributes the
// block r_e,i = w_e / n_e * (y_sim(x_i) - y_i) (n_e = max |y| if "normalize", else 1), y_sim
// from the experiment's Simulator (registry.hpp). Ceres sees one parameter block, the scaled
// free parameters z = value / scale, with the table's bounds.
// Derivatives: central differences in z, or forward ones with fd_scheme "forward" (step
// fd_step * max(|z|, 1); one-sided at a bound or
// when one side fails), all columns x experiments run in one OpenMP loop inside a ceres
// EvaluationCallback, and every simulation is cached by parameter vector so that the value and
// the Jacobian at a point share runs (ceres evaluation_callback.h, docs/design.md).
// A trial point where any experiment throws (fe::SimulationFailure: element inversion, ...)
// makes its cost function return false: Ceres rejects the step and shrinks the trust region;
// the result counts these points (failed_points).
//
// The loop's pieces, one file each: prepare_stages.cpp (input to PreparedExperiment),
// evaluator.hpp (simulation cache, finite differences), experiment_cost.hpp (the Ceres blocks),
// local_fit.hpp (Levenberg-Marquardt), global_start.hpp (multistart / NLopt), latin_hypercube.hpp,
// quasi_static_guard.hpp, stage_statistics.hpp, identifiability.hpp, student_t.hpp,
// checkpoint.hpp, result_json.cpp, and calibrate.cpp (run_fit's stages).
//
// Example:
//   auto def = calib::fit::load_definition("fits/table1.json");
//   auto res = calib::fit::run_fit(def, calib::fit::default_registry(), {});
//   res.parameters.at("A2").value;   res.stages.back().ident.flags
#pragma once

#include "calib/fit/definition.hpp"
#include "calib/fit/identifiability.hpp"
#include "calib/fit/rate_split.hpp"
#include "calib/fit/parameters.hpp"
#include "calib/fit/registry.hpp"
#include "calib/fit/simulation_pool.hpp"

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace calib::fit {

// One experiment ready to run in one stage: measured points in the specimen's abscissa.
struct PreparedExperiment {
  std::string name, csv, specimen;
  std::string x_name, y_name;  // CSV column names (plots)
  std::string x_quantity;      // the specimen's abscissa quantity (SpecimenKind::x_quantity)
  std::vector<double> x_file;  // abscissa as read (internal units of the CSV's quantity)
  std::vector<double> x;       // abscissa in the specimen's quantity (simulator input)
  std::vector<double> y;       // measured, internal units
  std::vector<double>
      w;  // per point: residual_i = w_i * (sim_i - y_i) (weight, normaliser, 1/|y_i|)
  std::string weighting =
      "absolute";  // for the report: absolute, absolute / max abs(y) or relative
  Simulator simulate;
  ExperimentDef::QuasiStatic quasi_static =
      ExperimentDef::QuasiStatic::stop;  // the guard (definition.hpp)
};

// The quasi-static guard's finding for one experiment of one stage (definition.hpp): from which
// abscissa the simulated run stops being quasi-static, where it was seen and what was done.
struct QuasiStaticFlag {
  std::string experiment, reason;
  std::string x_quantity;  // the specimen's abscissa ("strain")
  double from = 0.0;       // in it: the first output point at which the criterion tripped
  double from_file = 0.0;  // the same abscissa in the CSV's x column (x_name)
  std::string x_name;
  std::size_t points_dropped = 0, points_total = 0;
  bool at_solution = false;  // false: at the stage's start (points dropped); true: at its solution
  std::string text() const;  // one line for flags, report.md and report.html
};

// The fit refused: an experiment's simulated run is not quasi-static over the measured points
// and its guard is "stop" (definition.hpp). calib fit exits 1 with what().
class QuasiStaticError : public std::runtime_error {
 public:
  QuasiStaticError(std::string stage, QuasiStaticFlag flag);
  const std::string& stage() const { return stage_; }
  const QuasiStaticFlag& flag() const { return flag_; }

 private:
  std::string stage_;
  QuasiStaticFlag flag_;
};

struct IterationRecord {
  int iteration = 0;  // within the stage
  double cost = 0.0, step_norm = 0.0, elapsed_s = 0.0;
  std::vector<double> values;  // free parameters, physical
};

struct ExperimentFit {
  std::string name, x_name, y_name;
  std::vector<double> x, measured, fitted;
  double rms = 0.0, r2 = 0.0, cost = 0.0;
  // How the residuals were weighted ("absolute", "absolute / max abs(y)", "relative") and their
  // rms after weighting, sqrt(2 cost / n): with relative residuals the relative scatter (the
  // synthetic set's 2 % noise should come back as ~0.02).
  std::string weighting = "absolute";
  double weighted_rms = 0.0;
};

struct GlobalStart {
  std::vector<double> start, end;  // free physical values
  double cost = 0.0;
  bool ok = true;
};

struct StageResult {
  std::string name;
  std::vector<std::string> experiments, free;
  ParameterTable parameters;  // after the stage
  double initial_cost = 0.0, cost = 0.0;
  int iterations = 0;
  int failed_points = 0;      // rejected trial points (a simulation failed)
  int failed_fd_points = 0;   // failed finite-difference perturbations (other side used)
  int fd_shrinks = 0;         // Jacobian columns taken with a shortened step (both sides failed)
  int jacobian_restarts = 0;  // solves restarted: an accepted point had no Jacobian
  long simulations = 0, fe_steps = 0;
  bool converged = false;
  std::string message, global_method;
  std::vector<GlobalStart> global_starts;
  std::vector<IterationRecord> history;
  std::vector<ExperimentFit> fits;
  Identifiability ident;
  ExperimentViews views;  // each experiment's share of the identifiability (identifiability.hpp)
  double wall_s = 0.0;
  double volume_fraction = 0.0;  // of the last specimen run with cords
  std::vector<QuasiStaticFlag>
      quasi_static;  // the guard's findings (definition.hpp), empty: all quasi-static
};

struct DruckerVerdict {
  bool stable = true;
  std::vector<std::string> unstable;  // "equibiaxial tension from nominal strain 1.19", ...
};

struct FitResult {
  std::string name;
  ParameterTable parameters;
  std::vector<StageResult> stages;
  DruckerVerdict drucker;  // of the fitted constants (with Prony terms: the instantaneous ones)
  // With Prony terms (models/prony.hpp): Drucker stability of the long-term constants
  // (models::long_term_material) and the impacts' load split into static, inertia and rate
  // (rate_split.hpp). Absent without Prony terms.
  std::optional<DruckerVerdict> drucker_long_term;
  std::optional<RateSplit> rate_split;
  int iterations = 0, failed_points = 0;
  double cost = 0.0, wall_s = 0.0;
  bool converged = false;
  bool interrupted = false;  // stopped by RunOptions::stop_after_iterations (checkpoint written)
  bool resumed = false;
};

struct RunOptions {
  bool resume = false;               // continue from output_dir/checkpoint.json
  std::ostream* progress = nullptr;  // one line per iteration; nullptr = silent
  // Fraction of the iteration budget used, (stage + iteration / max_iterations) / stages, at
  // every iteration, for a progress bar (calib/cli/progress.hpp); an upper bound on the work
  // left, since stages usually converge early. Empty = not called.
  std::function<void(double fraction)> on_progress;
  std::optional<std::filesystem::path> output_dir;  // overrides the definition's
  bool checkpoint = true;          // write output_dir/checkpoint.json after every iteration
  int stop_after_iterations = -1;  // testing: abort (as if killed) after this many iterations
  // Where the simulation batches run (simulation_pool.hpp); nullptr: here, OpenMP threads.
  // With an MPI pool every rank calls run_fit identically; give rank 0 alone the progress
  // stream and checkpoint = true.
  SimulationPool* pool = nullptr;
};

// Reads every experiment of every stage, converts abscissae, builds simulators: all checks that
// need no simulation. Throws io::InputError / std::invalid_argument.
std::vector<std::vector<PreparedExperiment>> prepare_stages(const FitDefinition& def,
                                                            const SpecimenRegistry& reg);

// Runs all stages (prepare_stages first, so bad input stops before any simulation).
FitResult run_fit(const FitDefinition& def, const SpecimenRegistry& reg, const RunOptions& options);
// The same on stages already prepared by prepare_stages(def, ...) (a caller that validated
// first, e.g. to report errors against the definition file, does not read the curves twice).
FitResult run_fit(const FitDefinition& def,
                  const std::vector<std::vector<PreparedExperiment>>& prepared,
                  const RunOptions& options);

DruckerVerdict drucker_verdict(const models::MaterialSet& m);

// The --json object: A1, A2, nu, cord_E, cord_area, cord_angle_deg, cost, iterations, wall_s,
// converged, failed_points, stages [...] (each with quasi_static_dropped [...]), std_errors {...},
// flags [...] (identifiability and the quasi-static guard's), drucker_stable.
nlohmann::json result_json(const FitResult& r);

}  // namespace calib::fit

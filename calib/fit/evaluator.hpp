// The fit's simulation cache and finite differences: every experiment of a stage evaluated at
// scaled free parameters z (calibrate.hpp), each simulation run once per parameter vector and
// kept, so that the value and the Jacobian at a point, the relative offset and the statistics at
// the solution share runs (docs/design.md). The missing simulations of a point and its
// finite-difference neighbours run as one batch: here in one OpenMP loop, or over the ranks of a
// SimulationPool (simulation_pool.hpp).
//
// Derivatives: central differences in z, or forward ones (OptimizerOptions::fd_central), step
// fd_step * max(|z|, 1); one-sided at a bound or when one side fails, shortened (h/4, h/16) when
// both sides fail.
//
// Example:
//   Evaluator ev(prepared[0], table, def.material, stage.optimizer, nullptr);
//   ev.prepare(z, true);                      // one batch: z and its neighbours
//   std::optional<double> c = ev.cost(z);     // nullopt: a simulation failed at z
#pragma once

#include "calib/fit/calibrate.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace calib::fit {

class Evaluator {
 public:
  Evaluator(const std::vector<PreparedExperiment>& ex, const ParameterTable& table,
            const models::MaterialSet& base, const OptimizerOptions& opt, SimulationPool* pool);
  int nfree() const { return static_cast<int>(lb_.size()); }
  const std::vector<double>& lower() const { return lb_; }
  const std::vector<double>& upper() const { return ub_; }
  const std::vector<double>& scale() const { return scale_; }
  std::size_t experiments() const { return ex_.size(); }
  const PreparedExperiment& experiment(std::size_t e) const { return ex_[e]; }

  ParameterTable table_at(const std::vector<double>& z) const {
    ParameterTable t = table_;
    t.set_free_scaled(z);
    return t;
  }

  // Makes sure every simulation needed at z (and, with `jac`, at its finite-difference
  // neighbours) is in the cache; the missing ones run in one parallel loop.
  void prepare(const std::vector<double>& z, bool jac);

  // Every simulation of every experiment at these points into the cache, as one batch: here in
  // one parallel loop, or spread over the ranks of the pool (simulation_pool.hpp).
  void run_points(const std::vector<std::vector<double>>& points);

  // Residual block of experiment e at z; false if its simulation failed (counted once per point).
  bool residuals(std::size_t e, const std::vector<double>& z, double* r);

  // Row-major Jacobian block (n_e x nfree) of experiment e at z with respect to z.
  bool jacobian(std::size_t e, const std::vector<double>& z, double* J);

  // Stacked residuals and Jacobian (in z) over all experiments.
  bool stacked(const std::vector<double>& z, Eigen::VectorXd* r, Eigen::MatrixXd* J);

  std::optional<double> cost(const std::vector<double>& z);

  const std::vector<double>* simulated(std::size_t e, const std::vector<double>& z);

  // The quasi-static verdict of experiment e's run at z (SimOutput::quasi_static_until and its
  // reason): +infinity while quasi-static, and for a run that threw (a failed point instead).
  std::pair<double, std::string> quasi_static(std::size_t e, const std::vector<double>& z);

  int failed_points() const { return static_cast<int>(failed_centers_.size()); }
  int failed_fd() const { return static_cast<int>(failed_fd_.size()); }
  int fd_shrinks() const { return static_cast<int>(fd_shrinks_.size()); }
  long simulations() const { return simulations_; }
  long fe_steps() const { return fe_steps_; }
  double volume_fraction() const { return volume_fraction_; }
  const std::string& last_failure() const { return last_failure_; }

 private:
  struct Entry {
    bool ok = false;
    std::vector<double> y;
    long steps = 0;
    double volume_fraction = 0.0;
    std::string error;
    double quasi_static_until = std::numeric_limits<double>::infinity();
    std::string quasi_static_reason;
  };
  using Point = std::optional<std::vector<double>>;
  SimulationOutcome run_one(const SimulationTask& t) const;
  void store(const SimulationTask& t, SimulationOutcome& o);
  double fd_h(const std::vector<double>& z, int j) const {
    return fd_step_ * std::max(std::abs(z[j]), 1.0);
  }
  // `factor` < 1: the shortened steps of jacobian()'s fallback.
  Point backward(const std::vector<double>& z, int j, double factor = 1.0) const;
  std::pair<Point, Point> neighbours(const std::vector<double>& z, int j,
                                     double factor = 1.0) const;

  const std::vector<PreparedExperiment>& ex_;
  ParameterTable table_;
  models::MaterialSet base_;
  double fd_step_;
  bool fd_central_ = true;
  int threads_;
  SimulationPool* pool_ = nullptr;  // nullptr: run batches here
  std::vector<double> cost_hint_;   // per experiment, seconds of its last run
  std::vector<double> lb_, ub_, scale_;
  std::map<std::pair<std::size_t, std::vector<double>>, Entry> cache_;
  std::set<std::vector<double>> failed_centers_;
  // Counted once each, however often a Jacobian is asked for (Ceres, the relative offset and
  // finish_stage all ask at the same points): failed neighbours (experiment, point) and
  // Jacobian columns taken with a shortened step (experiment, point, parameter).
  std::set<std::pair<std::size_t, std::vector<double>>> failed_fd_;
  std::set<std::tuple<std::size_t, std::vector<double>, int>> fd_shrinks_;
  long simulations_ = 0, fe_steps_ = 0;
  double volume_fraction_ = 0.0;
  std::string last_failure_;
};

// Scaled free values z back to physical ones (z_j * scale_j).
std::vector<double> physical(const Evaluator& ev, const std::vector<double>& z);

}  // namespace calib::fit

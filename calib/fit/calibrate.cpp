#include "calib/fit/calibrate.hpp"

#include "calib/io/atomic_file.hpp"
#include "calib/io/csv.hpp"
#include "models/rubber_drucker.hpp"

#include <ceres/ceres.h>
#include <ceres/evaluation_callback.h>
#include <nlopt.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <ostream>
#include <random>
#include <set>
#include <tuple>
#include <sstream>
#include <stdexcept>

namespace calib::fit {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// ---------------------------------------------------------------------------------------------
// Simulation cache and finite differences.
// Shortened finite-difference steps tried when both neighbours of a point fail: h/4, h/16.
constexpr int kFdShrinks = 2;
constexpr double kFdShrinkFactor = 0.25;

std::string fmt_num(double v);

class Evaluator {
 public:
  Evaluator(const std::vector<PreparedExperiment>& ex, const ParameterTable& table,
            const models::MaterialSet& base, const OptimizerOptions& opt, SimulationPool* pool)
      : ex_(ex),
        table_(table),
        base_(base),
        fd_step_(opt.fd_step),
        fd_central_(opt.fd_central),
        threads_(opt.threads),
        pool_(pool),
        cost_hint_(ex.size(), 1.0) {
    for (int i : table_.free_indices()) {
      const Parameter& p = table_.rows()[i];
      lb_.push_back(p.lower / p.scale);
      ub_.push_back(p.upper / p.scale);
      scale_.push_back(p.scale);
    }
  }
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
  void prepare(const std::vector<double>& z, bool jac) {
    std::vector<std::vector<double>> points{z};
    if (jac)
      for (int j = 0; j < nfree(); ++j) {
        const auto [p, m] = neighbours(z, j);
        if (p) points.push_back(*p);
        if (m) points.push_back(*m);
      }
    // Bounded memory on very long fits; only here, never inside jacobian() (it holds references).
    if (cache_.size() > 50000) cache_.clear();
    run_points(points);
  }

  // Every simulation of every experiment at these points into the cache, as one batch: here in
  // one parallel loop, or spread over the ranks of the pool (simulation_pool.hpp).
  void run_points(const std::vector<std::vector<double>>& points) {
    std::vector<SimulationTask> tasks;
    for (const auto& p : points)
      for (std::size_t e = 0; e < ex_.size(); ++e)
        if (!cache_.count({e, p})) tasks.push_back({e, p});
    if (tasks.empty()) return;
    const auto run_one = [this](const SimulationTask& t) {
      const auto t0 = Clock::now();
      SimulationOutcome o;
      try {
        const models::MaterialSet m = table_at(t.z).apply(base_);
        SimOutput s = ex_[t.experiment].simulate(m, ex_[t.experiment].x);
        if (s.y.size() != ex_[t.experiment].x.size())
          throw std::runtime_error("simulator returned a curve of the wrong length");
        for (double v : s.y)
          if (!std::isfinite(v)) throw std::runtime_error("simulator returned a non-finite value");
        o = {true,
             std::move(s.y),
             s.steps,
             s.volume_fraction,
             0.0,
             {},
             s.quasi_static_until,
             std::move(s.quasi_static_reason),
             s.ends_early};
      } catch (const std::exception& err) {
        o = {false, {},   0, 0.0, 0.0, err.what(), std::numeric_limits<double>::infinity(),
             {},    false};
      }
      o.seconds = seconds_since(t0);
      return o;
    };
    std::vector<SimulationOutcome> out;
    if (pool_) {
      out = pool_->run(tasks, cost_hint_, run_one, threads_);
    } else {
      out.resize(tasks.size());
      const int nt = threads_ > 0 ? threads_ : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(nt)
      for (std::size_t k = 0; k < tasks.size(); ++k) out[k] = run_one(tasks[k]);
    }
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      simulations_ += 1;
      fe_steps_ += out[k].steps;
      if (out[k].ok && out[k].volume_fraction > 0.0) volume_fraction_ = out[k].volume_fraction;
      // Load balancing of the next batches: the last run time of each experiment (every rank
      // sees the same, gathered, numbers).
      if (out[k].ok && out[k].seconds > 0.0) cost_hint_[tasks[k].experiment] = out[k].seconds;
      // A curve that ends before the last point fitted (the static path's Newton failed) has no
      // values there: a failed point, rejected like an inverted element (definition.hpp).
      const auto& xs = ex_[tasks[k].experiment].x;
      const bool short_curve = out[k].ok && out[k].ends_early &&
                               out[k].quasi_static_until <= *std::max_element(xs.begin(), xs.end());
      if (short_curve)
        out[k].error = "the run ends at " + fmt_num(out[k].quasi_static_until) + " (" +
                       out[k].quasi_static_reason + ")";
      cache_[{tasks[k].experiment, tasks[k].z}] = Entry{out[k].ok && !short_curve,
                                                        std::move(out[k].y),
                                                        out[k].steps,
                                                        out[k].volume_fraction,
                                                        std::move(out[k].error),
                                                        out[k].quasi_static_until,
                                                        std::move(out[k].quasi_static_reason)};
    }
  }

  // Residual block of experiment e at z; false if its simulation failed (counted once per point).
  bool residuals(std::size_t e, const std::vector<double>& z, double* r) {
    prepare(z, false);
    const Entry& en = cache_.at({e, z});
    if (!en.ok) {
      if (failed_centers_.insert(z).second) last_failure_ = ex_[e].name + ": " + en.error;
      return false;
    }
    const auto& ex = ex_[e];
    for (std::size_t i = 0; i < ex.y.size(); ++i) r[i] = ex.w[i] * (en.y[i] - ex.y[i]);
    return true;
  }

  // Row-major Jacobian block (n_e x nfree) of experiment e at z with respect to z.
  bool jacobian(std::size_t e, const std::vector<double>& z, double* J) {
    prepare(z, true);
    const auto& ex = ex_[e];
    const std::size_t n = ex.y.size();
    const Entry& c = cache_.at({e, z});
    if (!c.ok) return false;
    // A neighbour's entry, or nullptr if it is absent or its simulation failed (then counted, once
    // per experiment and point however often the Jacobian is asked for).
    const auto usable = [&](const Point& pt) -> const Entry* {
      if (!pt) return nullptr;
      const Entry& en = cache_.at({e, *pt});
      if (en.ok) return &en;
      failed_fd_.insert({e, *pt});
      return nullptr;
    };
    for (int j = 0; j < nfree(); ++j) {
      auto [p, mm] = neighbours(z, j);
      const Entry* ep = usable(p);
      if (!mm && p && !ep) {
        // Forward scheme and the forward simulation failed: fall back to the backward point.
        mm = backward(z, j);
        if (mm) run_points({*mm});
      }
      const Entry* em = usable(mm);
      // Both neighbours failed (an element inverted on either side: a point next to a failing
      // region, such as the Drucker-unstable A1 < 0 of an unconstrained rubber fit): shorter steps,
      // both sides in one batch, before the block gives up. A shorter step raises the quotient's
      // noise (noise / h, definition.hpp), but a noisy column lets Levenberg-Marquardt go on,
      // where a failed Jacobian at an accepted point ends the solve.
      for (int shrink = 1; !ep && !em && shrink <= kFdShrinks; ++shrink) {
        const double f = std::pow(kFdShrinkFactor, shrink);
        auto [sp, sm] = neighbours(z, j, f);
        if (!sm) sm = backward(z, j, f);
        std::vector<std::vector<double>> batch;
        if (sp) batch.push_back(*sp);
        if (sm) batch.push_back(*sm);
        if (batch.empty()) break;
        run_points(batch);
        ep = usable(sp);
        em = usable(sm);
        if (ep || em) fd_shrinks_.insert({e, z, j}), p = sp, mm = sm;
      }
      const Entry* hi = ep ? ep : &c;
      const Entry* lo = em ? em : &c;
      if (hi == lo) return false;  // every neighbour failed or is absent
      const double dz = (ep ? (*p)[j] : z[j]) - (em ? (*mm)[j] : z[j]);
      for (std::size_t i = 0; i < n; ++i) J[i * nfree() + j] = ex.w[i] * (hi->y[i] - lo->y[i]) / dz;
    }
    return true;
  }

  // Stacked residuals and Jacobian (in z) over all experiments.
  bool stacked(const std::vector<double>& z, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
    prepare(z, J != nullptr);
    std::size_t m = 0;
    for (const auto& e : ex_) m += e.y.size();
    if (r) r->resize(static_cast<Eigen::Index>(m));
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Jr(
        static_cast<Eigen::Index>(m), nfree());
    std::size_t row = 0;
    for (std::size_t e = 0; e < ex_.size(); ++e) {
      std::vector<double> rb(ex_[e].y.size());
      if (!residuals(e, z, rb.data())) return false;
      if (r)
        for (std::size_t i = 0; i < rb.size(); ++i)
          (*r)[static_cast<Eigen::Index>(row + i)] = rb[i];
      if (J && nfree() > 0 && !jacobian(e, z, Jr.data() + row * nfree())) return false;
      row += rb.size();
    }
    if (J) *J = Jr;
    return true;
  }

  std::optional<double> cost(const std::vector<double>& z) {
    Eigen::VectorXd r;
    if (!stacked(z, &r, nullptr)) return std::nullopt;
    return 0.5 * r.squaredNorm();
  }

  const std::vector<double>* simulated(std::size_t e, const std::vector<double>& z) {
    prepare(z, false);
    const Entry& en = cache_.at({e, z});
    return en.ok ? &en.y : nullptr;
  }

  // The quasi-static verdict of experiment e's run at z (SimOutput::quasi_static_until and its
  // reason): +infinity while quasi-static, and for a run that threw (a failed point instead).
  std::pair<double, std::string> quasi_static(std::size_t e, const std::vector<double>& z) {
    prepare(z, false);
    const Entry& en = cache_.at({e, z});
    return {en.quasi_static_until, en.quasi_static_reason};
  }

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
  double fd_h(const std::vector<double>& z, int j) const {
    return fd_step_ * std::max(std::abs(z[j]), 1.0);
  }
  // `factor` < 1: the shortened steps of jacobian()'s fallback.
  Point backward(const std::vector<double>& z, int j, double factor = 1.0) const {
    const double h = factor * fd_h(z, j);
    Point m;
    if (z[j] - h >= lb_[j]) m = z, (*m)[j] = z[j] - h;
    return m;
  }
  std::pair<Point, Point> neighbours(const std::vector<double>& z, int j,
                                     double factor = 1.0) const {
    const double h = factor * fd_h(z, j);
    Point p;
    if (z[j] + h <= ub_[j]) p = z, (*p)[j] = z[j] + h;
    // Forward scheme: the backward point only where the forward one would leave the bounds.
    return {p, fd_central_ || !p ? backward(z, j, factor) : Point{}};
  }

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

// One residual block = one experiment; values come from the shared Evaluator.
class ExperimentCost final : public ceres::CostFunction {
 public:
  ExperimentCost(Evaluator& ev, std::size_t e) : ev_(ev), e_(e) {
    set_num_residuals(static_cast<int>(ev.experiment(e).y.size()));
    mutable_parameter_block_sizes()->push_back(ev.nfree());
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const std::vector<double> z(parameters[0], parameters[0] + ev_.nfree());
    if (!ev_.residuals(e_, z, residuals)) return false;  // failed run: Ceres rejects the step
    if (jacobians && jacobians[0] && !ev_.jacobian(e_, z, jacobians[0])) return false;
    return true;
  }

 private:
  Evaluator& ev_;
  std::size_t e_;
};

// Runs all experiments (and the finite-difference neighbours) of a point in one parallel batch
// before Ceres asks the residual blocks one by one (ceres/evaluation_callback.h).
class BatchCallback final : public ceres::EvaluationCallback {
 public:
  BatchCallback(Evaluator& ev, const std::vector<double>& z) : ev_(ev), z_(z) {}
  void PrepareForEvaluation(bool evaluate_jacobians, bool /*new_evaluation_point*/) override {
    ev_.prepare(z_, evaluate_jacobians);
  }

 private:
  Evaluator& ev_;
  const std::vector<double>& z_;
};

class IterationHook final : public ceres::IterationCallback {
 public:
  explicit IterationHook(std::function<ceres::CallbackReturnType(const ceres::IterationSummary&)> f)
      : f_(std::move(f)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override { return f_(s); }

 private:
  std::function<ceres::CallbackReturnType(const ceres::IterationSummary&)> f_;
};

// Noise floor of an FE objective: the curves of an explicit run move by ~1e-6 of themselves
// when a parameter changes (time step and output sampling change with it), so near the minimum
// Levenberg-Marquardt keeps proposing steps whose predicted decrease is below that noise; each
// is rejected and the trust region only halves (from 1e4: ~13 rejections, each a full set of
// simulations, before the step shrinks). Measured on fits/table1_angle_45.json: rejected steps
// of 0.0055 raised the cost by 5.5e-4 of itself, run after run. Three rejections in a row, each
// within 1e-3 of the cost, mean no trial point is measurably better: stop as converged (a
// rejected step far from the minimum raises the cost by far more).
constexpr int kNoiseFloorRejections = 3;
constexpr int kMaxJacobianRestarts = 4;
constexpr double kNoiseFloorRelativeChange = 1e-3;

struct LocalOutcome {
  std::vector<double> z;
  double initial_cost = 0.0, cost = 0.0, radius = 0.0;
  int iterations = 0;
  int jacobian_restarts = 0;  // solves restarted after an accepted point without a Jacobian
  double relative_offset = std::numeric_limits<double>::quiet_NaN();  // at the last iteration
  bool converged = false, aborted = false, failed = false;
  std::string message;
};

std::string fmt_num(double v);

// Bates-Watts relative offset at z (OptimizerOptions::relative_offset): sqrt(p_GN (n - p) / (p C))
// with p_GN = |J J^+ r|^2 / 2 the Gauss-Newton model's decrease and C = |r|^2 / 2 (then
// |Q2' r|^2 = 2 (C - p_GN)). NaN where it cannot be formed.
double relative_offset(Evaluator& ev, const std::vector<double>& z) {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  if (!ev.stacked(z, &r, &J)) return std::numeric_limits<double>::quiet_NaN();
  const auto n = r.size(), p = J.cols();
  if (p == 0 || n <= p) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd step = J.colPivHouseholderQr().solve(r);
  const double q1 = (J * step).squaredNorm(), q2 = r.squaredNorm() - q1;
  if (!(q2 > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt((q1 / static_cast<double>(p)) / (q2 / static_cast<double>(n - p)));
}

// Levenberg-Marquardt from z0. on_iter(summary, z) is called after every iteration (z holds
// the current accepted point); returning false aborts.
LocalOutcome local_fit(Evaluator& ev, std::vector<double> z0, const OptimizerOptions& o,
                       double radius0, int max_iterations,
                       const std::function<bool(const ceres::IterationSummary&,
                                                const std::vector<double>&)>& on_iter) {
  LocalOutcome out;
  std::vector<double> z = std::move(z0);
  if (ev.nfree() == 0 || max_iterations == 0) {
    const auto c = ev.cost(z);
    out.z = z;
    out.initial_cost = out.cost = c.value_or(kNaN);
    out.converged = c.has_value();
    out.failed = !c;
    out.message = ev.nfree() == 0 ? "no free parameters" : "max_iterations = 0";
    out.radius = radius0;
    return out;
  }
  BatchCallback batch(ev, z);
  ceres::Problem::Options po;
  po.evaluation_callback = &batch;
  ceres::Problem problem(po);
  for (std::size_t e = 0; e < ev.experiments(); ++e)
    problem.AddResidualBlock(std::make_unique<ExperimentCost>(ev, e).release(), nullptr, z.data());
  for (int j = 0; j < ev.nfree(); ++j) {
    if (ev.lower()[j] > -1e299) problem.SetParameterLowerBound(z.data(), j, ev.lower()[j]);
    if (ev.upper()[j] < 1e299) problem.SetParameterUpperBound(z.data(), j, ev.upper()[j]);
  }
  int noise_rejections = 0;
  bool noise_floor = false, offset_converged = false;
  // Restarts (see below): iteration numbers continue across them, and a restart's iteration 0
  // is the accepted point already reported.
  int it_offset = 0, last_iteration = 0;
  bool restarting = false, have_good = false;
  std::vector<double> z_good = z;  // the last point whose Jacobian Ceres has (the last callback's)
  IterationHook hook([&](const ceres::IterationSummary& s0) {
    ceres::IterationSummary s = s0;
    s.iteration += it_offset;
    last_iteration = s.iteration;
    out.radius = s.trust_region_radius;
    z_good = z;
    have_good = true;
    if (restarting && s0.iteration == 0) return ceres::SOLVER_CONTINUE;
    if (on_iter && !on_iter(s, z)) return ceres::SOLVER_ABORT;
    if (s.iteration > 0 && !s.step_is_successful &&
        std::abs(s.cost_change) <= kNoiseFloorRelativeChange * std::abs(s.cost))
      ++noise_rejections;
    else
      noise_rejections = 0;
    if (noise_rejections >= kNoiseFloorRejections) {
      noise_floor = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    // Bates-Watts relative offset at the current point (definition.hpp), from the residuals and
    // the Jacobian Ceres has just had: all cached, no simulation.
    if (o.relative_offset > 0.0) {
      const double R = relative_offset(ev, z);
      if (std::isfinite(R)) out.relative_offset = R;
      if (R < o.relative_offset) {
        offset_converged = true;
        return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      }
    }
    return ceres::SOLVER_CONTINUE;
  });
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.initial_trust_region_radius = radius0;
  // With bounds, Ceres 2.1 runs a projected Armijo line search along every trust-region step
  // (TrustRegionMinimizer::DoLineSearch) before it evaluates the candidate. Two costs for an FE
  // objective: (1) with the default CUBIC interpolation each line-search point asks for the
  // gradient, i.e. a whole finite-difference Jacobian (E (1 + c P) simulations instead of E) —
  // measured on fits/table1.json's first stage: every evaluation was a Jacobian batch and each
  // rejected step cost ~24 simulations (~30 s); (2) when the full step fails Armijo, the search
  // shrinks it along the same direction until the simulations' noise lets a tiny step pass, and
  // the stage then stops on the parameter tolerance instead of the trust region rejecting the
  // step. (Table 1's stage-1 stop at cost 0.030 against 0.0049 was the finite-difference step,
  // not this: it happens with 20 contractions and with one alike at fd_step 1e-3, and with
  // neither at 1e-2; definition.hpp.) So: function
  // values only (BISECTION) and a single trial (the full, bound-projected step): if it fails
  // Armijo the line search reports failure, Ceres keeps the full step, and the trust region
  // accepts or rejects it and shrinks its radius as Levenberg-Marquardt does without bounds.
  so.line_search_interpolation_type = ceres::BISECTION;
  so.max_num_line_search_step_size_iterations = 1;
  so.num_threads = 1;  // the parallelism is in Evaluator::prepare
  so.update_state_every_iteration = true;
  so.callbacks.push_back(&hook);
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  out.initial_cost = sum.initial_cost;
  // A step accepted at a point where no Jacobian can be computed, even with the shortened steps
  // of Evaluator::jacobian (every neighbour inverts an element), ends a Ceres solve with
  // FAILURE ("Residual and Jacobian evaluation failed"): TrustRegionMinimizer evaluates the
  // Jacobian only after accepting the step. Treat that point as a failed trial instead: go back
  // to the last point with a Jacobian and restart with a quarter of the trust region, so the
  // next step is shorter and lands elsewhere. (Random starts 4 and 5 of fits/table1.json end at
  // the START of a stage that Ceres cannot evaluate - its compression run inverts - which no
  // restart can help: see the Drucker constraint of fits/table1.json.)
  for (int restart = 1;
       sum.termination_type == ceres::FAILURE && have_good && restart <= kMaxJacobianRestarts;
       ++restart) {
    const int done = last_iteration;
    if (done >= max_iterations) break;
    ++out.jacobian_restarts;
    z = z_good;
    it_offset = done;
    restarting = true;
    so.max_num_iterations = max_iterations - done;
    so.initial_trust_region_radius = std::max(out.radius * 0.25, so.min_trust_region_radius * 10);
    sum = ceres::Solver::Summary();
    ceres::Solve(so, &problem, &sum);
  }
  if (sum.termination_type == ceres::FAILURE && restarting)
    z = z_good;  // never end on the undifferentiable point
  out.z = z;
  out.cost = sum.termination_type == ceres::FAILURE && restarting ? ev.cost(z).value_or(kNaN)
                                                                  : sum.final_cost;
  out.iterations = last_iteration;
  out.aborted = sum.termination_type == ceres::USER_FAILURE;
  out.failed = sum.termination_type == ceres::FAILURE;
  out.converged =
      sum.termination_type == ceres::CONVERGENCE ||
      ((noise_floor || offset_converged) && sum.termination_type == ceres::USER_SUCCESS);
  out.message = noise_floor ? "noise floor: " + std::to_string(kNoiseFloorRejections) +
                                  " rejected steps in a row changed the cost by <= 1e-3 of itself"
                : offset_converged ? "relative offset " + fmt_num(out.relative_offset) + " < " +
                                         fmt_num(o.relative_offset) +
                                         " (Bates-Watts: within that fraction of the confidence "
                                         "radius of the least-squares point)"
                                   : sum.message;
  if (out.jacobian_restarts > 0)
    out.message += " (after " + std::to_string(out.jacobian_restarts) + " restart" +
                   (out.jacobian_restarts > 1 ? "s" : "") +
                   " from the previous point: an accepted point had no Jacobian)";
  return out;
}

std::vector<double> physical(const Evaluator& ev, const std::vector<double>& z) {
  std::vector<double> v(z.size());
  for (std::size_t j = 0; j < z.size(); ++j) v[j] = z[j] * ev.scale()[j];
  return v;
}

// Latin hypercube in the box [lb, ub] (finite bounds required), seeded: reproducible starts.
std::vector<std::vector<double>> latin_hypercube(const std::vector<double>& lb,
                                                 const std::vector<double>& ub, int n,
                                                 unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t d = lb.size();
  std::vector<std::vector<double>> pts(n, std::vector<double>(d));
  for (std::size_t j = 0; j < d; ++j) {
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    for (int i = 0; i < n; ++i) pts[i][j] = lb[j] + (perm[i] + u(rng)) / n * (ub[j] - lb[j]);
  }
  return pts;
}

double student_t975(int dof) {
  static const double table[] = {12.706, 4.303, 3.182, 2.776, 2.571,
                                 2.447,  2.365, 2.306, 2.262, 2.228};
  if (dof <= 0) return kNaN;
  if (dof <= 10) return table[dof - 1];
  // Cornish-Fisher expansion about the normal quantile (error < 1e-3 for dof > 10).
  const double z = 1.959963984540054, v = dof;
  return z + (z * z * z + z) / (4 * v) +
         (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * v * v);
}

json history_json(const std::vector<IterationRecord>& h) {
  json a = json::array();
  for (const auto& r : h)
    a.push_back({{"iteration", r.iteration},
                 {"cost", r.cost},
                 {"step_norm", r.step_norm},
                 {"elapsed_s", r.elapsed_s},
                 {"values", r.values}});
  return a;
}
std::vector<IterationRecord> history_from(const json& a) {
  std::vector<IterationRecord> h;
  for (const auto& r : a)
    h.push_back({r.at("iteration").get<int>(), r.at("cost").get<double>(),
                 r.at("step_norm").get<double>(), r.at("elapsed_s").get<double>(),
                 r.at("values").get<std::vector<double>>()});
  return h;
}

json stage_json(const StageResult& s) {
  return {{"name", s.name},
          {"values", s.parameters.values()},
          {"initial_cost", s.initial_cost},
          {"cost", s.cost},
          {"iterations", s.iterations},
          {"failed_points", s.failed_points},
          {"fd_shrinks", s.fd_shrinks},
          {"jacobian_restarts", s.jacobian_restarts},
          {"converged", s.converged},
          {"message", s.message},
          {"global_method", s.global_method},
          {"wall_s", s.wall_s},
          {"history", history_json(s.history)}};
}

// Fitted curves, per-experiment statistics and identifiability at the stage's solution.
void finish_stage(StageResult& st, Evaluator& ev, const std::vector<double>& z) {
  st.fits.clear();
  for (std::size_t e = 0; e < ev.experiments(); ++e) {
    const auto& ex = ev.experiment(e);
    ExperimentFit f{ex.name, ex.x_name, ex.y_name, ex.x_file, ex.y, {}, 0, 0, 0, ex.weighting, 0};
    if (const auto* y = ev.simulated(e, z)) {
      f.fitted = *y;
      double ss = 0, st_ = 0, mean = 0, wss = 0;
      for (double v : ex.y) mean += v / ex.y.size();
      for (std::size_t i = 0; i < ex.y.size(); ++i) {
        const double d = f.fitted[i] - ex.y[i];
        ss += d * d;
        wss += ex.w[i] * ex.w[i] * d * d;
        st_ += (ex.y[i] - mean) * (ex.y[i] - mean);
      }
      f.rms = std::sqrt(ss / ex.y.size());
      f.r2 = st_ > 0 ? 1.0 - ss / st_ : kNaN;
      f.cost = 0.5 * wss;
      f.weighted_rms = std::sqrt(wss / ex.y.size());
    } else {
      f.rms = f.r2 = f.cost = f.weighted_rms = kNaN;
    }
    st.fits.push_back(std::move(f));
  }
  if (ev.nfree() > 0) {
    Eigen::MatrixXd J;
    if (ev.stacked(z, nullptr, &J)) {
      for (int j = 0; j < ev.nfree(); ++j) J.col(j) /= ev.scale()[j];
      st.ident = analyse_identifiability(J, st.free, physical(ev, z), st.cost);
    } else {
      st.ident.determined = false;
      st.ident.flags.push_back(
          "Jacobian at the solution could not be computed (simulation failed at a "
          "finite-difference point)");
    }
  }
  st.failed_points = ev.failed_points();
  st.failed_fd_points = ev.failed_fd();
  st.fd_shrinks = ev.fd_shrinks();
  st.simulations = ev.simulations();
  st.fe_steps = ev.fe_steps();
  st.volume_fraction = ev.volume_fraction();
}

std::string fmt_num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// Quasi-static guard (definition.hpp): verdicts per experiment, +infinity = quasi-static.
struct GuardVerdicts {
  std::vector<double> until;
  std::vector<std::string> reason;
};

json guard_json(const GuardVerdicts& g) {
  json u = json::array();
  for (double v : g.until) u.push_back(std::isfinite(v) ? json(v) : json(nullptr));
  return {{"until", u}, {"reason", g.reason}};
}
GuardVerdicts guard_from(const json& j) {
  GuardVerdicts g;
  for (const auto& v : j.at("until"))
    g.until.push_back(v.is_null() ? std::numeric_limits<double>::infinity() : v.get<double>());
  g.reason = j.at("reason").get<std::vector<std::string>>();
  return g;
}

GuardVerdicts judge_at(Evaluator& ev, const std::vector<double>& z) {
  GuardVerdicts g;
  for (std::size_t e = 0; e < ev.experiments(); ++e) {
    auto [u, r] = ev.quasi_static(e, z);
    g.until.push_back(u);
    g.reason.push_back(std::move(r));
  }
  return g;
}

QuasiStaticFlag guard_flag(const PreparedExperiment& ex, double until, const std::string& reason,
                           bool at_solution) {
  QuasiStaticFlag f;
  f.experiment = ex.name;
  f.reason = reason;
  f.x_quantity = ex.x_quantity;
  f.from = until;
  f.from_file = until + (ex.x_file.front() -
                         ex.x.front());  // strain <-> stretch: a constant offset (prepare_stages)
  f.x_name = ex.x_name;
  f.points_total = ex.x.size();
  f.points_dropped = static_cast<std::size_t>(
      std::count_if(ex.x.begin(), ex.x.end(), [&](double x) { return x >= until; }));
  f.at_solution = at_solution;
  return f;
}

// At the stage's start: "stop" experiments with measured points at or past the strain of loss
// refuse the fit; "valid_range" ones lose those points for the whole stage (flags returned).
std::vector<QuasiStaticFlag> apply_guard(const std::string& stage,
                                         std::vector<PreparedExperiment>& ex,
                                         const GuardVerdicts& g) {
  std::vector<QuasiStaticFlag> flags;
  for (std::size_t e = 0; e < ex.size(); ++e) {
    QuasiStaticFlag f = guard_flag(ex[e], g.until[e], g.reason[e], false);
    if (f.points_dropped == 0) continue;
    if (ex[e].quasi_static == ExperimentDef::QuasiStatic::stop) throw QuasiStaticError(stage, f);
    if (f.points_total - f.points_dropped < 2) throw QuasiStaticError(stage, f);
    PreparedExperiment& p = ex[e];
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.x.size(); ++i)
      if (p.x[i] < g.until[e])
        p.x_file[n] = p.x_file[i], p.x[n] = p.x[i], p.y[n] = p.y[i], p.w[n] = p.w[i], ++n;
    p.x_file.resize(n), p.x.resize(n), p.y.resize(n), p.w.resize(n);
    flags.push_back(std::move(f));
  }
  return flags;
}

// At the stage's solution, on the points fitted: a loss inside them refuses ("stop") or is
// flagged ("valid_range").
void check_solution(StageResult& st, const std::vector<PreparedExperiment>& ex,
                    const GuardVerdicts& g) {
  for (std::size_t e = 0; e < ex.size(); ++e) {
    QuasiStaticFlag f = guard_flag(ex[e], g.until[e], g.reason[e], true);
    if (f.points_dropped == 0) continue;
    if (ex[e].quasi_static == ExperimentDef::QuasiStatic::stop) throw QuasiStaticError(st.name, f);
    st.quasi_static.push_back(std::move(f));
  }
}

}  // namespace

std::string QuasiStaticFlag::text() const {
  const std::string at =
      x_quantity + " " + fmt_num(from) +
      (x_name != x_quantity ? " (" + x_name + " " + fmt_num(from_file) + ")" : "");
  std::string s = experiment + ": the simulated run is not quasi-static from " + at + " (" +
                  reason + ") at the stage's " + (at_solution ? "solution" : "start");
  if (at_solution)
    s += "; " + std::to_string(points_dropped) + " of the " + std::to_string(points_total) +
         " points fitted lie at or past it and were fitted anyway (narrow \"range\" or re-run from "
         "here to drop them)";
  else
    s += ": " + std::to_string(points_dropped) + " of " + std::to_string(points_total) +
         " measured points (" + x_quantity + " >= " + fmt_num(from) + ") dropped from this stage";
  return s;
}

QuasiStaticError::QuasiStaticError(std::string stage, QuasiStaticFlag flag)
    : std::runtime_error(
          "experiment '" + flag.experiment + "', stage '" + stage +
          "': the simulated run is not quasi-static from " + flag.x_quantity + " " +
          fmt_num(flag.from) + " (" + flag.reason + ") at the stage's " +
          (flag.at_solution ? "solution" : "start parameters") + "; " +
          std::to_string(flag.points_dropped) + " of " + std::to_string(flag.points_total) +
          " measured points lie at or past it" +
          (flag.points_total - flag.points_dropped < 2 ? " (fewer than 2 would be left)" : "") +
          ". The fit does not fit them: set \"quasi_static\": \"valid_range\" (the experiment's or "
          "the definition's "
          "key, fits/README.md) to fit only the points before it, or change the loading or "
          "\"range\""),
      stage_(std::move(stage)),
      flag_(std::move(flag)) {}

// ---------------------------------------------------------------------------------------------
std::vector<std::vector<PreparedExperiment>> prepare_stages(const FitDefinition& def,
                                                            const SpecimenRegistry& reg) {
  // Read every CSV once (all InputErrors surface here, before any simulation).
  std::map<std::string, io::Curve> curves;
  for (const auto& e : def.experiments) {
    if (!reg.has(e.specimen))
      throw std::invalid_argument("experiment '" + e.name + "': " + std::string([&] {
                                    try {
                                      reg.at(e.specimen);
                                    } catch (const std::invalid_argument& err) {
                                      return std::string(err.what());
                                    }
                                    return std::string();
                                  }()));
    io::CurveSpec spec;
    spec.x = e.x_columns;
    spec.y = e.y_columns;
    curves.emplace(e.name, io::read_curve(e.csv, spec));
  }
  std::vector<std::vector<PreparedExperiment>> out;
  for (const auto& st : def.stages) {
    std::vector<PreparedExperiment> list;
    for (const auto& e : def.experiments) {
      if (!st.experiments.empty() &&
          std::find(st.experiments.begin(), st.experiments.end(), e.name) == st.experiments.end())
        continue;
      const io::Curve& c = curves.at(e.name);
      const SpecimenKind& kind = reg.at(e.specimen);
      const std::string where = "experiment '" + e.name + "' (" + e.csv.string() + ")";
      PreparedExperiment p;
      p.name = e.name;
      p.csv = e.csv.string();
      p.specimen = e.specimen;
      p.x_name = c.x_name;
      p.y_name = c.y_name;
      p.x_quantity = kind.x_quantity;
      p.quasi_static = e.quasi_static;
      if (c.y_quantity != kind.y_quantity)
        throw std::invalid_argument(where + ": column '" + c.y_name + "' is " + c.y_quantity +
                                    ", specimen " + e.specimen + " gives " + kind.y_quantity);
      auto convert = [&](double x) {
        if (c.x_quantity == kind.x_quantity) return x;
        if (c.x_quantity == "strain" && kind.x_quantity == "stretch") return 1.0 + x;
        if (c.x_quantity == "stretch" && kind.x_quantity == "strain") return x - 1.0;
        throw std::invalid_argument(where + ": abscissa '" + c.x_name + "' is " + c.x_quantity +
                                    ", specimen " + e.specimen + " needs " + kind.x_quantity);
      };
      double ymax = 0.0;
      for (std::size_t i = 0; i < c.x.size(); ++i) {
        if (e.range && (c.x[i] < e.range->first || c.x[i] > e.range->second)) continue;
        p.x_file.push_back(c.x[i]);
        p.x.push_back(convert(c.x[i]));
        p.y.push_back(c.y[i]);
        ymax = std::max(ymax, std::abs(c.y[i]));
      }
      if (p.x.size() < 2) throw std::invalid_argument(where + ": fewer than 2 points inside range");
      const bool relative = e.residual == ExperimentDef::Residual::relative;
      if ((e.normalize || relative) && !(ymax > 0))
        throw std::invalid_argument(where +
                                    (e.normalize ? ": normalize" : ": residual \"relative\"") +
                                    " with an all-zero curve");
      p.w.assign(p.y.size(), e.weight / (e.normalize ? ymax : 1.0));
      if (relative) {
        for (std::size_t i = 0; i < p.y.size(); ++i)
          p.w[i] = e.weight / std::max(std::abs(p.y[i]), e.relative_floor * ymax);
        p.weighting = "relative";
      } else if (e.normalize) {
        p.weighting = "absolute / max abs(y)";
      }
      json settings = e.settings;
      for (const auto& [k, v] : st.settings.items()) settings[k] = v;
      try {
        p.simulate = kind.make(settings);
      } catch (const std::invalid_argument& err) {
        throw std::invalid_argument(where + ", stage '" + st.name + "': " + err.what());
      }
      list.push_back(std::move(p));
    }
    if (list.empty()) throw std::invalid_argument("stage '" + st.name + "': no experiments");
    out.push_back(std::move(list));
  }
  return out;
}

Identifiability analyse_identifiability(const Eigen::MatrixXd& J,
                                        const std::vector<std::string>& names,
                                        const std::vector<double>& values, double cost) {
  Identifiability id;
  id.names = names;
  const Eigen::Index m = J.rows(), n = J.cols();
  // Log-scaled columns d r / d ln p = p d r / d p: the singular values then compare relative
  // changes of every parameter (use the value's magnitude; a zero value keeps unit scaling).
  Eigen::MatrixXd Jl = J;
  for (Eigen::Index j = 0; j < n; ++j)
    Jl.col(j) *= std::abs(values[j]) > 1e-12 ? std::abs(values[j]) : 1.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jl, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  const double smax = s.size() ? s(0) : 0.0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    id.singular_values.push_back(s(i));
    id.relative_singular.push_back(smax > 0 ? s(i) / smax : 0.0);
  }
  // Covariance sigma^2 (J^T J)^-1 in the log-scaled coordinates by SVD, truncated at the
  // not-determined directions, then mapped back: cov_p = D cov_l D, D = diag(|p|).
  id.sigma2 = m > n ? 2.0 * cost / static_cast<double>(m - n) : kNaN;
  constexpr double kUndetermined =
      1e-6;  // relative singular value: a direction the data do not fix
  constexpr double kWeak = 1e-3;
  Eigen::MatrixXd cov_l = Eigen::MatrixXd::Zero(n, n);
  std::vector<bool> undetermined(static_cast<std::size_t>(n), false);
  const Eigen::MatrixXd V = svd.matrixV();
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double rel = smax > 0 ? s(i) / smax : 0.0;
    if (rel > kUndetermined) {
      cov_l += V.col(i) * V.col(i).transpose() / (s(i) * s(i));
    } else {
      for (Eigen::Index j = 0; j < n; ++j)
        if (std::abs(V(j, i)) > 0.1) undetermined[j] = true;
    }
    if (rel <= kWeak) {
      id.determined = false;
      std::vector<double> dir(V.col(i).data(), V.col(i).data() + n);
      id.null_directions.push_back(dir);
      // Name the combination: moving ln p along v leaves the residuals unchanged, so the data fix
      // only products prod p_j^a_j with sum a_j v_j = 0. For two parameters v = (v1, v2):
      // p1 * p2^(-v1/v2); for (1, -1)/sqrt2 that is p1 * p2 (e.g. cord E * A).
      std::vector<Eigen::Index> involved;
      for (Eigen::Index j = 0; j < n; ++j)
        if (std::abs(V(j, i)) > 0.1) involved.push_back(j);
      std::string msg = std::string(rel <= kUndetermined ? "not determined" : "poorly determined") +
                        " by the data: direction (relative singular value " + fmt_num(rel) +
                        ") of ln-parameters";
      for (auto j : involved) msg += " " + names[j] + " " + fmt_num(V(j, i));
      if (involved.size() == 2) {
        const double a = -V(involved[0], i) / V(involved[1], i);
        msg += "; only " + names[involved[0]] + " * " + names[involved[1]] + "^" + fmt_num(a) +
               " is determined";
      }
      const bool EA = std::count_if(involved.begin(), involved.end(), [&](Eigen::Index j) {
                        return names[j] == "cord_E" || names[j] == "cord_area";
                      }) == 2;
      if (EA)
        msg +=
            ". Cord E and area enter quasi-static tests only as the axial stiffness E*A: fix one "
            "of them "
            "(the paper fixed E = 250 MPa, [KM07] section 4) and fit the other";
      id.flags.push_back(msg);
    }
  }
  Eigen::VectorXd d(n);
  for (Eigen::Index j = 0; j < n; ++j)
    d(j) = std::abs(values[j]) > 1e-12 ? std::abs(values[j]) : 1.0;
  id.covariance = id.sigma2 * d.asDiagonal() * cov_l * d.asDiagonal();
  id.correlation = Eigen::MatrixXd::Zero(n, n);
  // Correlation from the untruncated pseudo-inverse shape (so an exactly degenerate pair shows
  // |rho| = 1 rather than 0): use (J^T J + eps I)^-1 with eps far below every kept value.
  Eigen::MatrixXd JtJ = Jl.transpose() * Jl;
  const double eps = 1e-14 * (smax * smax + 1e-300);
  Eigen::MatrixXd C = (JtJ + eps * Eigen::MatrixXd::Identity(n, n)).inverse();
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b)
      id.correlation(a, b) = C(a, b) / std::sqrt(C(a, a) * C(b, b));
  const double t = student_t975(static_cast<int>(m - n));
  for (Eigen::Index j = 0; j < n; ++j) {
    const double se = undetermined[j] ? kNaN : std::sqrt(std::max(id.covariance(j, j), 0.0));
    id.std_error.push_back(se);
    id.ci_low.push_back(values[j] - t * se);
    id.ci_high.push_back(values[j] + t * se);
    if (undetermined[j])
      for (Eigen::Index b = 0; b < n; ++b) id.covariance(j, b) = id.covariance(b, j) = kNaN;
  }
  // Pairs: |rho| > 0.99 the data hardly separate them; |rho| > 0.95 only weakly (a 5 % error of
  // one is then compensated by the other within the noise: the no-45-degree cord fit of
  // fits/table1_angle.json lands 13 % off in area at |rho(area, angle)| = 0.968). Either way the
  // pair is reported as not determined, with the remedy where calib knows one.
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = a + 1; b < n; ++b) {
      const double rho = std::abs(id.correlation(a, b));
      if (!(rho > 0.95)) continue;
      id.determined = false;
      std::string msg = "|correlation(" + names[a] + ", " + names[b] + ")| = " + fmt_num(rho) +
                        (rho > 0.99 ? " > 0.99: the data hardly separate them"
                                    : " > 0.95: the data separate them only weakly");
      const double sa = id.std_error[static_cast<std::size_t>(a)],
                   sb = id.std_error[static_cast<std::size_t>(b)];
      if (std::isfinite(sa) && std::isfinite(sb) && values[a] != 0.0 && values[b] != 0.0)
        msg += " (95 % intervals +-" + fmt_num(100 * t * sa / std::abs(values[a])) + " % and +-" +
               fmt_num(100 * t * sb / std::abs(values[b])) + " %)";
      const auto is = [&](const char* x, const char* y) {
        return (names[a] == x && names[b] == y) || (names[a] == y && names[b] == x);
      };
      if (is("cord_area", "cord_angle_deg") || is("cord_E", "cord_angle_deg"))
        msg +=
            ". A tension test along the tyre direction sees the cords only through their axial "
            "stiffness "
            "resolved on the load, E*A times a function of the angle, so a smaller angle trades "
            "for a smaller area; "
            "tension at another in-plane angle separates them: add a tension_x experiment cut at "
            "45 degrees "
            "(specimen setting \"specimen_angle_deg\": 45, embedded cords; "
            "fits/table1_angle_45.json)";
      id.flags.push_back(msg);
    }
  return id;
}

DruckerVerdict drucker_verdict(const models::MaterialSet& m) {
  DruckerVerdict v;
  const auto r = models::drucker_report(models::rubber_law(m));
  v.stable = r.stable;
  for (const auto& c : r.checks)
    if (c.first_unstable_strain)
      v.unstable.push_back(std::string(models::to_string(c.mode)) +
                           (c.tension ? " tension" : " compression") + " from nominal strain " +
                           fmt_num(*c.first_unstable_strain));
  return v;
}

FitResult run_fit(const FitDefinition& def, const SpecimenRegistry& reg, const RunOptions& opt) {
  return run_fit(def, prepare_stages(def, reg), opt);  // all validation first, no simulation
}

FitResult run_fit(const FitDefinition& def,
                  const std::vector<std::vector<PreparedExperiment>>& prepared,
                  const RunOptions& opt) {
  const auto t0 = Clock::now();
  const std::filesystem::path outdir = opt.output_dir.value_or(def.output_dir);
  const std::filesystem::path ckpath = outdir / "checkpoint.json";

  json ck;
  if (opt.resume) {
    std::ifstream in(ckpath);
    if (!in) throw std::invalid_argument("--resume: no checkpoint at " + ckpath.string());
    try {
      in >> ck;
    } catch (const json::exception& e) {
      throw std::invalid_argument("--resume: unreadable checkpoint " + ckpath.string() + ": " +
                                  e.what());
    }
    if (ck.value("definition", json()) != def.source)
      throw std::invalid_argument("--resume: checkpoint " + ckpath.string() +
                                  " belongs to a different fit definition");
  }
  const double wall_before = opt.resume ? ck.value("wall_s", 0.0) : 0.0;

  FitResult res;
  res.name = def.name;
  res.resumed = opt.resume;
  ParameterTable table = def.parameters;
  json completed = json::array();
  int total_iterations = 0;
  const int ck_stage = opt.resume ? ck.at("stage").get<int>() : 0;

  for (std::size_t k = 0; k < def.stages.size(); ++k) {
    const StageDef& sd = def.stages[k];
    const auto ts = Clock::now();
    StageResult st;
    st.name = sd.name;
    for (const auto& e : prepared[k]) st.experiments.push_back(e.name);
    const bool restored_done = opt.resume && static_cast<int>(k) < ck_stage;
    const bool restored_current =
        opt.resume && static_cast<int>(k) == ck_stage && ck.contains("current");
    // Free flags of the stage.
    if (sd.free)
      for (auto& p : table.rows())
        p.free = std::find(sd.free->begin(), sd.free->end(), p.name) != sd.free->end();
    else
      for (auto& p : table.rows()) p.free = def.parameters.at(p.name).free;
    st.free = table.free_names();
    st.global_method = sd.optimizer.global.method;

    if (restored_done) {
      const json& c = ck.at("completed").at(k);
      table.set_values(c.at("values").get<std::vector<double>>());
      st.parameters = table;
      st.initial_cost = c.at("initial_cost").get<double>();
      st.cost = c.at("cost").get<double>();
      st.iterations = c.at("iterations").get<int>();
      st.converged = c.at("converged").get<bool>();
      st.message = c.at("message").get<std::string>();
      st.wall_s = c.at("wall_s").get<double>();
      st.history = history_from(c.at("history"));
      std::vector<PreparedExperiment> stage_ex = prepared[k];
      if (c.contains("quasi_static"))
        st.quasi_static = apply_guard(sd.name, stage_ex, guard_from(c.at("quasi_static")));
      Evaluator ev(stage_ex, table, def.material, sd.optimizer, opt.pool);
      finish_stage(st, ev, table.free_scaled());
      check_solution(st, stage_ex, judge_at(ev, table.free_scaled()));
      st.failed_points += c.at("failed_points").get<int>();
      st.jacobian_restarts = c.value("jacobian_restarts", 0);
      total_iterations += st.iterations;
      completed.push_back(c);
      res.stages.push_back(std::move(st));
      continue;
    }

    double radius = sd.optimizer.initial_trust_region_radius;
    int it_offset = 0;
    bool global_done = false;
    int prior_failed = 0;
    if (restored_current) {
      const json& c = ck.at("current");
      table.set_values(c.at("values").get<std::vector<double>>());
      radius = c.at("radius").get<double>();
      it_offset = c.at("iterations").get<int>();
      st.history = history_from(c.at("history"));
      st.initial_cost = c.at("initial_cost").get<double>();
      global_done = c.at("global_done").get<bool>();
      prior_failed = c.at("failed_points").get<int>();
      total_iterations = ck.at("total_iterations").get<int>();
    } else {
      for (const auto& [n, v] : sd.set) table.at(n).value = v;
    }

    // Quasi-static guard (definition.hpp): every experiment judged once at the stage's start
    // (on resume: the verdicts the stage started with, from the checkpoint), which fixes the
    // stage's point set. The probe's runs are the first evaluation's when nothing is dropped.
    std::vector<PreparedExperiment> stage_ex = prepared[k];
    Evaluator probe(prepared[k], table, def.material, sd.optimizer, opt.pool);
    const GuardVerdicts start_verdicts =
        restored_current && ck.at("current").contains("quasi_static")
            ? guard_from(ck.at("current").at("quasi_static"))
            : judge_at(probe, table.free_scaled());
    st.quasi_static = apply_guard(sd.name, stage_ex, start_verdicts);
    Evaluator ev = st.quasi_static.empty()
                       ? std::move(probe)
                       : Evaluator(stage_ex, table, def.material, sd.optimizer, opt.pool);
    std::vector<double> z = table.free_scaled();
    auto write_checkpoint = [&](const std::vector<double>& zc, double r, int its, bool gdone) {
      if (!opt.checkpoint) return;
      ParameterTable t = ev.table_at(zc);
      json j{{"definition", def.source},
             {"stage", k},
             {"completed", completed},
             {"total_iterations", total_iterations},
             {"wall_s", wall_before + seconds_since(t0)},
             {"current",
              {{"values", t.values()},
               {"radius", r},
               {"iterations", its},
               {"history", history_json(st.history)},
               {"initial_cost", st.initial_cost},
               {"global_done", gdone},
               {"failed_points", prior_failed + ev.failed_points()},
               {"quasi_static", guard_json(start_verdicts)}}}};
      io::write_file_atomically(ckpath, j.dump(1));
    };

    // Global phase.
    const GlobalOptions& g = sd.optimizer.global;
    if (!global_done && g.method != "none" && ev.nfree() > 0) {
      for (int j = 0; j < ev.nfree(); ++j)
        if (!(ev.lower()[j] > -1e299 && ev.upper()[j] < 1e299))
          throw std::invalid_argument(
              "stage '" + sd.name + "': global start needs finite bounds on every free parameter");
      if (g.method == "multistart") {
        auto starts = latin_hypercube(ev.lower(), ev.upper(), g.starts, g.seed);
        starts.insert(starts.begin(), z);  // the definition's own start competes too
        std::vector<double> best = z;
        double best_cost = std::numeric_limits<double>::infinity();
        for (const auto& s0 : starts) {
          const LocalOutcome lo =
              local_fit(ev, s0, sd.optimizer, sd.optimizer.initial_trust_region_radius,
                        sd.optimizer.max_iterations, {});
          GlobalStart gs{physical(ev, s0), physical(ev, lo.z), lo.cost,
                         !lo.failed && std::isfinite(lo.cost)};
          st.global_starts.push_back(gs);
          if (gs.ok && lo.cost < best_cost) best_cost = lo.cost, best = lo.z;
          if (opt.progress)
            *opt.progress << "[" << sd.name << "] multistart " << st.global_starts.size() << "/"
                          << starts.size() << " cost " << fmt_num(lo.cost) << "  elapsed "
                          << fmt_num(seconds_since(t0)) << " s\n";
        }
        z = best;
      } else {
        nlopt::opt no(static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(g.method.c_str())),
                      static_cast<unsigned>(ev.nfree()));
        no.set_lower_bounds(ev.lower());
        no.set_upper_bounds(ev.upper());
        no.set_maxeval(g.max_evaluations);
        struct Ctx {
          Evaluator* ev;
        } ctx{&ev};
        no.set_min_objective(
            [](unsigned n, const double* x, double*, void* data) {
              auto* c = static_cast<Ctx*>(data);
              const auto v = c->ev->cost(std::vector<double>(x, x + n));
              return v ? *v : 1e300;  // failed run: worst possible value
            },
            &ctx);
        if (g.method.rfind("GN_", 0) == 0 || g.method.rfind("GD_", 0) == 0) no.set_population(0);
        // NLopt's stochastic methods seed from the clock unless told (NLopt reference,
        // "Pseudorandom numbers"): the definition's seed makes a fit repeatable, and every MPI rank
        // take the same path (simulation_pool.hpp).
        nlopt::srand(static_cast<unsigned long>(g.seed));
        std::vector<double> x = z;
        double fmin = 0.0;
        try {
          no.optimize(x, fmin);
        } catch (const nlopt::roundoff_limited&) {
        } catch (const std::runtime_error& e) {
          if (opt.progress)
            *opt.progress << "[" << sd.name << "] NLopt " << g.method << ": " << e.what() << "\n";
        }
        st.global_starts.push_back({physical(ev, z), physical(ev, x), fmin, fmin < 1e299});
        if (opt.progress)
          *opt.progress << "[" << sd.name << "] NLopt " << g.method << " " << no.get_numevals()
                        << " evaluations, cost " << fmt_num(fmin) << "\n";
        if (fmin < 1e299) z = x;
      }
      radius = sd.optimizer.initial_trust_region_radius;
    }
    global_done = true;

    // Local phase with progress and checkpoints.
    const auto tl = Clock::now();
    bool stop = false;
    auto on_iter = [&](const ceres::IterationSummary& s, const std::vector<double>& zc) {
      const int it = it_offset + s.iteration;
      if (s.iteration == 0 && it_offset > 0)
        return true;  // the resumed start is the checkpoint's last record
      if (s.iteration == 0 && !restored_current) st.initial_cost = s.cost;
      st.history.push_back({it, s.cost, s.step_norm, seconds_since(ts), physical(ev, zc)});
      if (s.iteration > 0) ++total_iterations;
      if (opt.progress) {
        const double el = seconds_since(tl);
        const int done = std::max(s.iteration, 1);
        const double eta = el / done * std::max(sd.optimizer.max_iterations - it, 0);
        std::ostringstream os;
        os << "[" << sd.name << "] it " << it << "  cost " << fmt_num(s.cost) << "  step "
           << fmt_num(s.step_norm) << (s.step_is_successful ? "" : " (rejected)");
        const auto v = physical(ev, zc);
        for (std::size_t j = 0; j < v.size(); ++j) os << "  " << st.free[j] << " " << fmt_num(v[j]);
        os << "  elapsed " << fmt_num(seconds_since(t0)) << " s  remaining <= " << fmt_num(eta)
           << " s\n";
        *opt.progress << os.str() << std::flush;
      }
      if (opt.on_progress)
        opt.on_progress(
            (static_cast<double>(k) +
             std::min(1.0, static_cast<double>(it) / std::max(sd.optimizer.max_iterations, 1))) /
            static_cast<double>(def.stages.size()));
      write_checkpoint(zc, s.trust_region_radius, it, true);
      if (opt.stop_after_iterations >= 0 && s.iteration > 0 &&
          total_iterations >= opt.stop_after_iterations) {
        stop = true;
        return false;
      }
      return true;
    };
    const int remaining = std::max(sd.optimizer.max_iterations - it_offset, 0);
    const LocalOutcome lo = local_fit(ev, z, sd.optimizer, radius, remaining, on_iter);
    if (stop) {
      res.interrupted = true;
      res.parameters = ev.table_at(lo.z);
      res.iterations = total_iterations;
      res.wall_s = wall_before + seconds_since(t0);
      return res;
    }
    if (lo.failed && !std::isfinite(lo.cost))
      throw std::runtime_error(
          "stage '" + sd.name +
          "': the fit could not evaluate its starting point: " + ev.last_failure());
    table = ev.table_at(lo.z);
    st.parameters = table;
    if (!restored_current) st.initial_cost = lo.initial_cost;
    st.cost = lo.cost;
    st.iterations = it_offset + lo.iterations;
    st.converged = lo.converged;
    st.message = lo.message;
    st.jacobian_restarts = lo.jacobian_restarts;
    finish_stage(st, ev, lo.z);
    check_solution(st, stage_ex, judge_at(ev, lo.z));
    st.failed_points += prior_failed;
    st.wall_s = seconds_since(ts) + (restored_current ? (st.history.empty() ? 0.0 : 0.0) : 0.0);
    completed.push_back(stage_json(st));
    completed.back()["quasi_static"] = guard_json(start_verdicts);
    if (opt.checkpoint) {
      json j{{"definition", def.source},
             {"stage", k + 1},
             {"completed", completed},
             {"total_iterations", total_iterations},
             {"wall_s", wall_before + seconds_since(t0)},
             {"finished", k + 1 == def.stages.size()}};
      io::write_file_atomically(ckpath, j.dump(1));
    }
    res.stages.push_back(std::move(st));
  }
  res.parameters = table;
  res.iterations = total_iterations;
  res.cost = res.stages.back().cost;
  res.converged = std::all_of(res.stages.begin(), res.stages.end(),
                              [](const StageResult& s) { return s.converged; });
  for (const auto& s : res.stages) res.failed_points += s.failed_points;
  res.drucker = drucker_verdict(table.apply(def.material));
  res.wall_s = wall_before + seconds_since(t0);
  return res;
}

json result_json(const FitResult& r) {
  json j;
  for (const auto& p : r.parameters.rows()) j[p.name] = p.value;
  j["name"] = r.name;
  j["cost"] = r.cost;
  j["iterations"] = r.iterations;
  j["wall_s"] = r.wall_s;
  j["converged"] = r.converged;
  j["interrupted"] = r.interrupted;
  j["failed_points"] = r.failed_points;
  j["drucker_stable"] = r.drucker.stable;
  json stages = json::array(), flags = json::array(), se = json::object();
  for (const auto& s : r.stages) {
    json sj{{"name", s.name},
            {"free", s.free},
            {"cost", s.cost},
            {"initial_cost", s.initial_cost},
            {"iterations", s.iterations},
            {"converged", s.converged},
            {"failed_points", s.failed_points},
            {"fd_shrinks", s.fd_shrinks},
            {"jacobian_restarts", s.jacobian_restarts},
            {"simulations", s.simulations},
            {"wall_s", s.wall_s}};
    json ex = json::array();
    for (const auto& f : s.fits)
      ex.push_back({{"name", f.name},
                    {"rms", f.rms},
                    {"r2", f.r2},
                    {"weighting", f.weighting},
                    {"weighted_rms", f.weighted_rms}});
    sj["experiments"] = ex;
    json qs = json::array();
    for (const auto& q : s.quasi_static) {
      qs.push_back({{"experiment", q.experiment},
                    {"x_quantity", q.x_quantity},
                    {"from", q.from},
                    {"x_name", q.x_name},
                    {"from_file", q.from_file},
                    {"points_dropped", q.at_solution ? 0 : q.points_dropped},
                    {"points_past", q.points_dropped},
                    {"points_total", q.points_total},
                    {"reason", q.reason},
                    {"at", q.at_solution ? "solution" : "start"}});
      flags.push_back(s.name + ": quasi-static guard: " + q.text());
    }
    sj["quasi_static_dropped"] = qs;
    stages.push_back(sj);
    for (const auto& f : s.ident.flags) flags.push_back(s.name + ": " + f);
    for (std::size_t i = 0; i < s.ident.names.size() && i < s.ident.std_error.size(); ++i) {
      const double v = s.ident.std_error[i];
      se[s.ident.names[i]] = std::isfinite(v) ? json(v) : json(nullptr);
    }
  }
  j["stages"] = stages;
  j["flags"] = flags;
  j["std_errors"] = se;
  return j;
}

}  // namespace calib::fit

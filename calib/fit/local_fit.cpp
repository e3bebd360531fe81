#include "calib/fit/local_fit.hpp"

#include "calib/fit/experiment_cost.hpp"
#include "calib/fit/missing_value.hpp"
#include "calib/fit/number_text.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

namespace calib::fit {
namespace {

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

// No solve: the cost at z alone (no free parameters, or max_iterations = 0).
LocalOutcome evaluate_only(Evaluator& ev, std::vector<double> z, double radius0) {
  LocalOutcome out;
  const auto c = ev.cost(z);
  out.z = std::move(z);
  out.initial_cost = out.cost = c.value_or(kNaN);
  out.converged = c.has_value();
  out.failed = !c;
  out.message = ev.nfree() == 0 ? "no free parameters" : "max_iterations = 0";
  out.radius = radius0;
  return out;
}

// One residual block per experiment on the parameter block z, with the table's finite bounds.
void add_residual_blocks(ceres::Problem& problem, Evaluator& ev, double* z) {
  for (std::size_t e = 0; e < ev.experiments(); ++e)
    problem.AddResidualBlock(std::make_unique<ExperimentCost>(ev, e).release(), nullptr, z);
  for (int j = 0; j < ev.nfree(); ++j) {
    if (ev.lower()[j] > -1e299) problem.SetParameterLowerBound(z, j, ev.lower()[j]);
    if (ev.upper()[j] < 1e299) problem.SetParameterUpperBound(z, j, ev.upper()[j]);
  }
}

ceres::Solver::Options solver_options(const OptimizerOptions& o, double radius0,
                                      int max_iterations) {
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
  // step. (An early stop of Table 1's stage 1, at cost 0.030 against 0.0049, comes from the
  // finite-difference step, not from this: it occurs with 20 contractions and with one alike at
  // fd_step 1e-3, and with neither at 1e-2; definition.hpp.) So: function
  // values only (BISECTION) and a single trial (the full, bound-projected step): if it fails
  // Armijo the line search reports failure, Ceres keeps the full step, and the trust region
  // accepts or rejects it and shrinks its radius as Levenberg-Marquardt does without bounds.
  so.line_search_interpolation_type = ceres::BISECTION;
  so.max_num_line_search_step_size_iterations = 1;
  so.num_threads = 1;  // the parallelism is in Evaluator::prepare
  so.update_state_every_iteration = true;
  so.logging_type = ceres::SILENT;
  return so;
}

// After every Ceres iteration: the caller's observer, the noise-floor and relative-offset stops,
// and the bookkeeping the restarts need (the last point whose Jacobian Ceres has).
class IterationMonitor final : public ceres::IterationCallback {
 public:
  IterationMonitor(Evaluator& ev, const std::vector<double>& z, const OptimizerOptions& o,
                   const IterationObserver& on_iter, LocalOutcome& out)
      : z_good(z), ev_(ev), z_(z), o_(o), on_iter_(on_iter), out_(out) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s0) override {
    ceres::IterationSummary s = s0;
    s.iteration += it_offset;
    last_iteration = s.iteration;
    out_.radius = s.trust_region_radius;
    z_good = z_;
    have_good = true;
    if (restarting && s0.iteration == 0) return ceres::SOLVER_CONTINUE;
    if (on_iter_ && !on_iter_(s, z_)) return ceres::SOLVER_ABORT;
    if (at_noise_floor(s)) {
      noise_floor = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    // Bates-Watts relative offset at the current point (definition.hpp), from the residuals and
    // the Jacobian Ceres has just had: all cached, no simulation.
    if (o_.relative_offset > 0.0) {
      const double R = relative_offset(ev_, z_);
      if (std::isfinite(R)) out_.relative_offset = R;
      if (R < o_.relative_offset) {
        offset_converged = true;
        return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      }
    }
    return ceres::SOLVER_CONTINUE;
  }

  bool noise_floor = false, offset_converged = false;
  // Restarts (local_fit): iteration numbers continue across them, and a restart's iteration 0
  // is the accepted point already reported.
  int it_offset = 0, last_iteration = 0;
  bool restarting = false, have_good = false;
  std::vector<double> z_good;  // the last point whose Jacobian Ceres has (the last callback's)

 private:
  // kNoiseFloorRejections rejected steps in a row, each within kNoiseFloorRelativeChange of the
  // cost.
  bool at_noise_floor(const ceres::IterationSummary& s) {
    if (s.iteration > 0 && !s.step_is_successful &&
        std::abs(s.cost_change) <= kNoiseFloorRelativeChange * std::abs(s.cost))
      ++noise_rejections_;
    else
      noise_rejections_ = 0;
    return noise_rejections_ >= kNoiseFloorRejections;
  }

  Evaluator& ev_;
  const std::vector<double>& z_;
  const OptimizerOptions& o_;
  const IterationObserver& on_iter_;
  LocalOutcome& out_;
  int noise_rejections_ = 0;
};

// A step accepted at a point where no Jacobian can be computed, even with the shortened steps
// of Evaluator::jacobian (every neighbour inverts an element), ends a Ceres solve with
// FAILURE ("Residual and Jacobian evaluation failed"): TrustRegionMinimizer evaluates the
// Jacobian only after accepting the step. Treat that point as a failed trial instead: go back
// to the last point with a Jacobian and restart with a quarter of the trust region, so the
// next step is shorter and lands elsewhere. (Random starts 4 and 5 of fits/table1.json end at
// the START of a stage that Ceres cannot evaluate - its compression run inverts - which no
// restart can help: see the Drucker constraint of fits/table1.json.)
void restart_after_failures(ceres::Problem& problem, ceres::Solver::Options& so,
                            ceres::Solver::Summary& sum, IterationMonitor& monitor,
                            std::vector<double>& z, int max_iterations, LocalOutcome& out) {
  for (int restart = 1; sum.termination_type == ceres::FAILURE && monitor.have_good &&
                        restart <= kMaxJacobianRestarts;
       ++restart) {
    const int done = monitor.last_iteration;
    if (done >= max_iterations) break;
    ++out.jacobian_restarts;
    z = monitor.z_good;
    monitor.it_offset = done;
    monitor.restarting = true;
    so.max_num_iterations = max_iterations - done;
    so.initial_trust_region_radius = std::max(out.radius * 0.25, so.min_trust_region_radius * 10);
    sum = ceres::Solver::Summary();
    ceres::Solve(so, &problem, &sum);
  }
}

// Why the solve stopped: the fit's own stops, else Ceres's message; restarts appended.
std::string outcome_message(const IterationMonitor& monitor, const ceres::Solver::Summary& sum,
                            const OptimizerOptions& o, const LocalOutcome& out) {
  std::string m =
      monitor.noise_floor ? "noise floor: " + std::to_string(kNoiseFloorRejections) +
                                " rejected steps in a row changed the cost by <= 1e-3 of itself"
      : monitor.offset_converged
          ? "relative offset " + fmt_num(out.relative_offset) + " < " + fmt_num(o.relative_offset) +
                " (Bates-Watts: within that fraction of the confidence radius of the "
                "least-squares point)"
          : sum.message;
  if (out.jacobian_restarts > 0)
    m += " (after " + std::to_string(out.jacobian_restarts) + " restart" +
         (out.jacobian_restarts > 1 ? "s" : "") +
         " from the previous point: an accepted point had no Jacobian)";
  return m;
}

}  // namespace

double relative_offset(Evaluator& ev, const std::vector<double>& z) {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  if (!ev.stacked(z, &r, &J)) return kNaN;
  const auto n = r.size(), p = J.cols();
  if (p == 0 || n <= p) return kNaN;
  const Eigen::VectorXd step = J.colPivHouseholderQr().solve(r);
  const double q1 = (J * step).squaredNorm(), q2 = r.squaredNorm() - q1;
  if (!(q2 > 0.0)) return kNaN;
  return std::sqrt((q1 / static_cast<double>(p)) / (q2 / static_cast<double>(n - p)));
}

LocalOutcome local_fit(Evaluator& ev, std::vector<double> z0, const OptimizerOptions& o,
                       double radius0, int max_iterations, const IterationObserver& on_iter) {
  if (ev.nfree() == 0 || max_iterations == 0) return evaluate_only(ev, std::move(z0), radius0);
  LocalOutcome out;
  std::vector<double> z = std::move(z0);
  BatchCallback batch(ev, z);
  ceres::Problem::Options po;
  po.evaluation_callback = &batch;
  ceres::Problem problem(po);
  add_residual_blocks(problem, ev, z.data());
  IterationMonitor monitor(ev, z, o, on_iter, out);
  ceres::Solver::Options so = solver_options(o, radius0, max_iterations);
  so.callbacks.push_back(&monitor);
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  out.initial_cost = sum.initial_cost;
  restart_after_failures(problem, so, sum, monitor, z, max_iterations, out);
  const bool failed_after_restart = sum.termination_type == ceres::FAILURE && monitor.restarting;
  if (failed_after_restart) z = monitor.z_good;  // never end on the undifferentiable point
  out.z = z;
  out.cost = failed_after_restart ? ev.cost(z).value_or(kNaN) : sum.final_cost;
  out.iterations = monitor.last_iteration;
  out.aborted = sum.termination_type == ceres::USER_FAILURE;
  out.failed = sum.termination_type == ceres::FAILURE;
  out.converged = sum.termination_type == ceres::CONVERGENCE ||
                  ((monitor.noise_floor || monitor.offset_converged) &&
                   sum.termination_type == ceres::USER_SUCCESS);
  out.message = outcome_message(monitor, sum, o, out);
  return out;
}

}  // namespace calib::fit

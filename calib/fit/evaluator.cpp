#include "calib/fit/evaluator.hpp"

#include "calib/fit/number_text.hpp"
#include "calib/fit/stopwatch.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace calib::fit {
namespace {

// Shortened finite-difference steps tried when both neighbours of a point fail: h/4, h/16.
constexpr int kFdShrinks = 2;
constexpr double kFdShrinkFactor = 0.25;

}  // namespace

Evaluator::Evaluator(const std::vector<PreparedExperiment>& ex, const ParameterTable& table,
                     const models::MaterialSet& base, const OptimizerOptions& opt,
                     SimulationPool* pool)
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

void Evaluator::prepare(const std::vector<double>& z, bool jac) {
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

// One simulation of a batch; a throwing simulator (fe::SimulationFailure, ...) is a failed
// outcome carrying its message.
SimulationOutcome Evaluator::run_one(const SimulationTask& t) const {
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
    o = {false, {}, 0, 0.0, 0.0, err.what(), std::numeric_limits<double>::infinity(), {}, false};
  }
  o.seconds = seconds_since(t0);
  return o;
}

// A batch's outcome into the cache, with the counters and the load-balancing hint.
void Evaluator::store(const SimulationTask& t, SimulationOutcome& o) {
  simulations_ += 1;
  fe_steps_ += o.steps;
  if (o.ok && o.volume_fraction > 0.0) volume_fraction_ = o.volume_fraction;
  // Load balancing of the next batches: the last run time of each experiment (every rank
  // sees the same, gathered, numbers).
  if (o.ok && o.seconds > 0.0) cost_hint_[t.experiment] = o.seconds;
  // A curve that ends before the last point fitted (the static path's Newton failed) has no
  // values there: a failed point, rejected like an inverted element (definition.hpp).
  const auto& xs = ex_[t.experiment].x;
  const bool short_curve =
      o.ok && o.ends_early && o.quasi_static_until <= *std::max_element(xs.begin(), xs.end());
  if (short_curve)
    o.error =
        "the run ends at " + fmt_num(o.quasi_static_until) + " (" + o.quasi_static_reason + ")";
  cache_[{t.experiment, t.z}] = Entry{o.ok && !short_curve,
                                      std::move(o.y),
                                      o.steps,
                                      o.volume_fraction,
                                      std::move(o.error),
                                      o.quasi_static_until,
                                      std::move(o.quasi_static_reason)};
}

void Evaluator::run_points(const std::vector<std::vector<double>>& points) {
  std::vector<SimulationTask> tasks;
  for (const auto& p : points)
    for (std::size_t e = 0; e < ex_.size(); ++e)
      if (!cache_.count({e, p})) tasks.push_back({e, p});
  if (tasks.empty()) return;
  std::vector<SimulationOutcome> out;
  if (pool_) {
    out = pool_->run(
        tasks, cost_hint_, [this](const SimulationTask& t) { return run_one(t); }, threads_);
  } else {
    out.resize(tasks.size());
    const int nt = threads_ > 0 ? threads_ : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(nt)
    for (std::size_t k = 0; k < tasks.size(); ++k) out[k] = run_one(tasks[k]);
  }
  for (std::size_t k = 0; k < tasks.size(); ++k) store(tasks[k], out[k]);
}

bool Evaluator::residuals(std::size_t e, const std::vector<double>& z, double* r) {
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

bool Evaluator::jacobian(std::size_t e, const std::vector<double>& z, double* J) {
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

bool Evaluator::stacked(const std::vector<double>& z, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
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
      for (std::size_t i = 0; i < rb.size(); ++i) (*r)[static_cast<Eigen::Index>(row + i)] = rb[i];
    if (J && nfree() > 0 && !jacobian(e, z, Jr.data() + row * nfree())) return false;
    row += rb.size();
  }
  if (J) *J = Jr;
  return true;
}

std::optional<double> Evaluator::cost(const std::vector<double>& z) {
  Eigen::VectorXd r;
  if (!stacked(z, &r, nullptr)) return std::nullopt;
  return 0.5 * r.squaredNorm();
}

const std::vector<double>* Evaluator::simulated(std::size_t e, const std::vector<double>& z) {
  prepare(z, false);
  const Entry& en = cache_.at({e, z});
  return en.ok ? &en.y : nullptr;
}

std::pair<double, std::string> Evaluator::quasi_static(std::size_t e,
                                                       const std::vector<double>& z) {
  prepare(z, false);
  const Entry& en = cache_.at({e, z});
  return {en.quasi_static_until, en.quasi_static_reason};
}

Evaluator::Point Evaluator::backward(const std::vector<double>& z, int j, double factor) const {
  const double h = factor * fd_h(z, j);
  Point m;
  if (z[j] - h >= lb_[j]) m = z, (*m)[j] = z[j] - h;
  return m;
}

std::pair<Evaluator::Point, Evaluator::Point> Evaluator::neighbours(const std::vector<double>& z,
                                                                    int j, double factor) const {
  const double h = factor * fd_h(z, j);
  Point p;
  if (z[j] + h <= ub_[j]) p = z, (*p)[j] = z[j] + h;
  // Forward scheme: the backward point only where the forward one would leave the bounds.
  return {p, fd_central_ || !p ? backward(z, j, factor) : Point{}};
}

std::vector<double> physical(const Evaluator& ev, const std::vector<double>& z) {
  std::vector<double> v(z.size());
  for (std::size_t j = 0; j < z.size(); ++j) v[j] = z[j] * ev.scale()[j];
  return v;
}

}  // namespace calib::fit

// Static-equilibrium path of the virtual laboratory (see static_simulate.hpp): the solver's
// settings, the observer of every converged state, the diagnostics print-out and the verdict.
#include "specimens/static_simulate.hpp"

#include "calib/fe/static/static_solver.hpp"
#include "specimens/specimen_measures.hpp"
#include "models/prony.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

namespace calib::specimens::detail {

namespace {

// Elongation (tension: both ends move) or platen travel at pseudo-time t.
double loading_displacement(const Built& b, bool tension, double t) {
  return tension ? 2.0 * b.prescribed_displacement(t) : b.prescribed_displacement(t);
}

// The solver settings: the explicit curve's strain sampling, Newton settings per test, the
// diagnostics read from the environment and the stability check.
fe::StaticOptions static_options(const Built& b, bool tension) {
  fe::StaticOptions opt;
  opt.t_end = b.t_end;
  opt.output_dt = b.t_end / (b.setup.output_points - 1);  // the explicit curve's bin width
  // Newton settings, measured with the exact tangent (StaticTangent::exact, 16 ms per tangent
  // on tension_x against 101 ms for the coloured FD one, CPU; tests/fe_static/bench_tangent.cpp).
  // The numeric Cholesky (~100 ms CPU for the 7 140-DOF tension tangents with METIS ordering and
  // Debian's ATLAS BLAS, ~35 ms for the prism) is the dominant cost, so the fewer
  // factorisations the better:
  //   tension: modified Newton (msbset 10, refactorise unless the residual drops 3x): tension_x
  //     80 steps, 370 iterations, 68 factorisations, 13.2 s CPU; full Newton 160 iterations but
  //     161 factorisations, 21.4 s CPU; same curve to 1e-12 either way (msbset 30 / omega 0.5:
  //     64 factorisations, no real gain).
  //   compression (walls tie and release nodes as the sides fold onto the platens): full Newton.
  //     Modified Newton, even refactorising at every step and contact pass, cuts steps (9-12 on
  //     the prism) and follows a different stick path (2 % of peak at 75 %: the stick solution is
  //     path dependent); full Newton keeps the FD path (3.5e-5 of peak) at 41 s CPU against 81 s.
  opt.max_setup_calls = tension ? 10 : 1;
  // Compression: the step in which a contact pass ties the side nodes that have rolled onto a
  // wall needs many line-searched Newton iterations; every other step takes 2-14 (rubber-only
  // cylinder, Setup::paper, 81 states: 37 iterations at 34 % strain, 82 at 37 %). Cutting the
  // step does not help there: the difficulty is the new tie, not the load increment. With
  // StaticOptions::max_newton_iterations at 30 the cylinder cut steps and stalled at 35.5 %;
  // at 200 it reaches 75 % in 80 steps, none cut, 426 iterations. Tension keeps
  // the default 30 (no walls, no ties).
  if (!tension) opt.max_newton_iterations = 200;
  // Diagnostics (comparisons and timings from the command line, no effect unless set):
  //   CALIB_STATIC_TANGENT = exact | finite_difference   (StaticOptions::tangent)
  //   CALIB_STATIC_MSBSET  = n                           (StaticOptions::max_setup_calls)
  //   CALIB_STATIC_RESMON  = omega                       (StaticOptions::residual_monitor)
  //   CALIB_STATIC_SETUP_EACH_STEP = 0 | 1               (StaticOptions::setup_each_step)
  //   CALIB_STATIC_STATS   = 1   prints the StaticStats time split to stderr (2: and every step)
  if (const char* e = std::getenv("CALIB_STATIC_TANGENT")) {
    const std::string v = e;
    if (v == "finite_difference" || v == "fd")
      opt.tangent = fe::StaticTangent::finite_difference;
    else if (v == "exact")
      opt.tangent = fe::StaticTangent::exact;
    else
      throw std::invalid_argument("CALIB_STATIC_TANGENT must be exact or finite_difference, not '" +
                                  v + "'");
  }
  if (const char* e = std::getenv("CALIB_STATIC_MSBSET"))
    opt.max_setup_calls = std::max(1, std::atoi(e));
  if (const char* e = std::getenv("CALIB_STATIC_RESMON")) opt.residual_monitor = std::atof(e);
  if (const char* e = std::getenv("CALIB_STATIC_SETUP_EACH_STEP"))
    opt.setup_each_step = std::atoi(e) != 0;
  // The quasi-static guard's stability check (fe::StaticOptions::check_stability): the first
  // output state whose tangent is not positive definite, where the equilibrium path has passed
  // a bifurcation or limit point (docs/prism-bifurcation.md).
  opt.check_stability = true;
  return opt;
}

// The observer of every converged output state, with the same definitions as the explicit run
// (specimen_simulate.cpp): tension = elongation (both ends move) and the reaction at the +end
// face along the load; compression = platen travel and the normal force on the platen.
class StaticRecorder {
 public:
  StaticRecorder(const Built& b, const SimulateOptions& options)
      : b_(b),
        tension_(is_tension(b.setup.test)),
        share_disp_(b.setup.cord_share_strain * b.gauge_length),
        conn_(options.vtu_dir ? flat_connectivity(b.rubber->connectivity())
                              : std::vector<fe::Index>{}),
        frame_dt_(b.t_end / std::max(1, options.vtu_frames - 1)) {
    if (options.vtu_dir) series_.emplace(*options.vtu_dir, to_string(b.setup.test));
  }

  void operator()(fe::Model&, const fe::StaticState& s) {
    const double t = s.time();
    if (s.positive_definite && !*s.positive_definite && !indefinite_at_)
      indefinite_at_ = loading_displacement(b_, tension_, t) / b_.gauge_length;
    const double disp = loading_displacement(b_, tension_, t);
    const double force =
        tension_ ? s.reaction(b_.load_nodes)[b_.load_dof] : s.wall_force(*b_.top_wall);
    const double cord = tension_ ? cord_mid_section_force(b_) : 0.0;
    const double support =
        tension_ ? 0.0 : s.wall_force(*b_.bottom_wall);  // = force at equilibrium
    if (b_.cords)
      for (double F : b_.cords->forces()) cord_force_max_ = std::max(cord_force_max_, F);
    if (tension_ && !share_taken_ && disp >= share_disp_) {
      // Interpolated to cord_share_strain between the two states around it (the explicit run
      // takes the first step past it, which is the same point within its dt).
      share_taken_ = true;
      const double w = disp > prev_disp_ ? (share_disp_ - prev_disp_) / (disp - prev_disp_) : 1.0;
      const double Fi = prev_force_ + w * (force - prev_force_),
                   Ci = prev_cord_ + w * (cord - prev_cord_);
      cord_share_ = Fi != 0 ? Ci / Fi : 0.0;
    }
    prev_disp_ = disp, prev_force_ = force, prev_cord_ = cord;
    c_time_.push_back(t);
    c_disp_.push_back(disp);
    c_force_.push_back(force);
    c_cord_.push_back(cord);
    c_support_.push_back(support);
    if (series_ && t >= next_frame_ - 1e-9 * frame_dt_) {
      write_vtu_frame(*series_, b_, conn_, t);
      next_frame_ += frame_dt_;
    }
  }

  std::size_t states() const { return c_time_.size(); }
  double last_time() const { return c_time_.back(); }
  const std::optional<double>& indefinite_at() const { return indefinite_at_; }

  // No inertia on the static path: the quasi-static check column is identically 0.
  Curve curve() const {
    return quasi_static_curve(b_, c_time_, c_disp_, c_force_, c_cord_, c_support_,
                              std::vector<double>(c_time_.size(), 0.0));
  }

  void record(RunStats& st) const {
    st.t_end = c_time_.empty() ? 0.0 : c_time_.back();
    st.cord_force_share = cord_share_;
    st.cord_force_max = cord_force_max_;
  }

 private:
  const Built& b_;
  const bool tension_;
  const double share_disp_;
  const std::vector<fe::Index> conn_;
  const double frame_dt_;
  std::optional<fe::PvdSeries> series_;
  double next_frame_ = 0.0;
  std::vector<double> c_time_, c_disp_, c_force_, c_cord_, c_support_;
  double cord_share_ = 0, cord_force_max_ = 0;
  bool share_taken_ = false;
  double prev_disp_ = 0, prev_force_ = 0, prev_cord_ = 0;
  std::optional<double> indefinite_at_;
};

// CALIB_STATIC_STATS = 1: the StaticStats time split to stderr; 2: and every step.
void print_static_stats(const Setup& setup, const fe::StaticOptions& opt,
                        const fe::StaticStats& ss) {
  if (std::getenv("CALIB_STATIC_STATS"))
    std::fprintf(
        stderr,
        "[static] %s: tangent %s, msbset %d: %d steps (%d cut), %d Newton, %d tangents (%d "
        "residuals inside), "
        "%d factorisations (%d LDLT), %d residuals; wall %.2f s = tangent %.2f + symbolic %.2f + "
        "numeric %.2f + solve %.2f + "
        "residual %.2f (FD residuals included in both) + other; %ld free / %ld constrained DOFs\n",
        to_string(setup.test),
        opt.tangent == fe::StaticTangent::exact ? "exact" : "finite_difference",
        opt.max_setup_calls, ss.steps, ss.failed_steps, ss.newton_iterations, ss.tangent_assemblies,
        ss.tangent_residual_evaluations, ss.factorizations, ss.ldlt_factorizations,
        ss.residual_evaluations, ss.wall_seconds, ss.tangent_seconds, ss.symbolic_seconds,
        ss.numeric_seconds, ss.solve_seconds, ss.residual_seconds, ss.free_dofs,
        ss.constrained_dofs);
  if (const char* e = std::getenv("CALIB_STATIC_STATS"); e && std::string(e) == "2")
    for (const auto& si : ss.step_info) {
      std::fprintf(stderr, "  t %.4f: %d it, %d setups, %d passes:", si.t, si.newton_iterations,
                   si.tangent_setups, si.contact_passes);
      for (double rr : si.residual_history) std::fprintf(stderr, " %.0e", rr);
      std::fprintf(stderr, "\n");
    }
}

// The verdict of the static curve: the quasi-static criteria without the KE one, then where the
// path ended (Newton failure at the first output point not reached) or turned unstable.
QuasiStaticVerdict static_verdict(const Built& b, const Curve& curve, const StaticRecorder& rec,
                                  const fe::StaticOptions& opt,
                                  const std::optional<fe::SimulationFailure>& newton_failure) {
  const bool tension = is_tension(b.setup.test);
  QuasiStaticVerdict v = judge_quasi_static(curve.column("strain").values,
                                            curve.column("stress").values, {}, b.setup.max_strain);
  if (newton_failure) {
    // The first output point the path did not reach (output points at k * output_dt).
    const double t_fail = std::min(
        b.t_end, (std::floor(rec.last_time() / opt.output_dt + 1e-9) + 1.0) * opt.output_dt);
    v.lose(QuasiStaticLoss::newton_failure,
           loading_displacement(b, tension, t_fail) / b.gauge_length, newton_failure->what());
  }
  // A tangent that is no longer positive definite: past a bifurcation or limit point the path
  // goes on as an unstable equilibrium (the fundamental path an implicit peer follows), which a
  // real specimen leaves.
  if (rec.indefinite_at())
    v.lose(QuasiStaticLoss::tangent_indefinite, *rec.indefinite_at(),
           "the tangent stiffness of the free DOFs is not positive definite: the "
           "equilibrium path has passed a "
           "bifurcation or limit point (the states past it are unstable)");
  return v;
}

}  // namespace

Result simulate_static(const models::MaterialSet& material, const Setup& setup,
                       const SimulateOptions& options) {
  if (is_impact(setup.test))
    throw std::invalid_argument(std::string("specimens::simulate: ") + to_string(setup.test) +
                                " is an impact (a free-mass wall): the static path has no inertia; "
                                "use the explicit solver");
  const auto t0 = std::chrono::steady_clock::now();
  // The static path has no clock: Prony terms give their long-term (relaxed) response, the
  // limit of a test slow against every tau (models/prony.hpp long_term_material).
  Built b = build(models::long_term_material(material), setup);
  fe::Model& model = b.model;
  // (fe::StaticSystem calls Model::initialize() itself: in wall_seconds here, in build_seconds
  // explicitly.)
  const double build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const fe::StaticOptions opt = static_options(b, is_tension(setup.test));
  StaticRecorder recorder(b, options);
  // A load step that cannot be converged (KINSOL fails down to the smallest step) ends the
  // equilibrium path there: the curve up to the last converged state is returned with the
  // verdict newton_failure at the first output point not reached, so that a caller sees how far
  // the static curve is valid instead of no curve. Other failures (setup) still throw.
  fe::StaticStats ss;
  std::optional<fe::SimulationFailure> newton_failure;
  try {
    ss = fe::solve_static_path(model, opt,
                               [&](fe::Model& m, const fe::StaticState& s) { recorder(m, s); });
  } catch (const fe::SimulationFailure& f) {
    if (f.kind() != fe::SimulationFailure::Kind::time_step_too_small || recorder.states() < 2)
      throw;
    newton_failure = f;
  }
  print_static_stats(setup, opt, ss);

  Result r;
  r.curve = recorder.curve();
  RunStats& st = r.stats;
  st.verdict = static_verdict(b, r.curve, recorder, opt, newton_failure);
  st.solver = Solver::static_equilibrium;
  st.steps = newton_failure ? static_cast<long>(recorder.states()) - 1 : ss.steps;
  st.newton_iterations = ss.newton_iterations;
  st.step_cuts = ss.failed_steps;
  st.tangent_assemblies = ss.tangent_assemblies;
  st.wall_seconds = ss.wall_seconds;
  st.build_seconds = build_seconds;
  recorder.record(st);
  record_model(b, st);
  return r;
}

}  // namespace calib::specimens::detail

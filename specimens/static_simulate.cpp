// Static-equilibrium path of the virtual laboratory (see static_simulate.hpp).
#include "specimens/static_simulate.hpp"

#include "calib/fe/static/static_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <optional>
#include <stdexcept>

namespace calib::specimens::detail {

Result simulate_static(const models::MaterialSet& material, const Setup& setup,
                       const SimulateOptions& options) {
  if (is_impact(setup.test))
    throw std::invalid_argument(std::string("specimens::simulate: ") + to_string(setup.test) +
                                " is an impact (a free-mass wall): the static path has no inertia; "
                                "use the explicit solver");
  const auto t0 = std::chrono::steady_clock::now();
  Built b = build(material, setup);
  fe::Model& model = b.model;
  // (fe::StaticSystem calls Model::initialize() itself: in wall_seconds here, in build_seconds
  // explicitly.)
  const double build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const bool tension = is_tension(setup.test);
  const int np = setup.output_points;
  fe::StaticOptions opt;
  opt.t_end = b.t_end;
  opt.output_dt = b.t_end / (np - 1);  // the explicit curve's bin width: same strain sampling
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

  std::vector<double> c_time, c_disp, c_force, c_cord, c_support;
  double cord_share = 0, cord_force_max = 0;
  bool share_taken = false;
  const double share_disp = setup.cord_share_strain * b.gauge_length;
  double prev_disp = 0, prev_force = 0, prev_cord = 0;
  const std::vector<fe::Index> conn =
      options.vtu_dir ? flat_connectivity(b.rubber->connectivity()) : std::vector<fe::Index>{};
  std::optional<fe::PvdSeries> series;
  if (options.vtu_dir) series.emplace(*options.vtu_dir, to_string(setup.test));
  const double frame_dt = b.t_end / std::max(1, options.vtu_frames - 1);
  double next_frame = 0.0;

  // The quasi-static guard's stability check (fe::StaticOptions::check_stability): the first
  // output state whose tangent is not positive definite, where the equilibrium path has passed
  // a bifurcation or limit point (docs/prism-bifurcation.md).
  opt.check_stability = true;
  std::optional<double> indefinite_at;
  auto measure = [&](fe::Model&, const fe::StaticState& s) {
    const double t = s.time();
    if (s.positive_definite && !*s.positive_definite && !indefinite_at)
      indefinite_at =
          (tension ? 2.0 * b.prescribed_displacement(t) : b.prescribed_displacement(t)) /
          b.gauge_length;
    // Same definitions as the explicit run (specimen.cpp simulate()): tension = elongation (both
    // ends move) and the reaction at the +end face along the load; compression = platen travel
    // and the normal force on the platen.
    const double disp = tension ? 2.0 * b.prescribed_displacement(t) : b.prescribed_displacement(t);
    const double force = tension ? s.reaction(b.load_nodes)[b.load_dof] : s.wall_force(*b.top_wall);
    const double cord = tension ? cord_mid_section_force(b) : 0.0;
    const double support = tension ? 0.0 : s.wall_force(*b.bottom_wall);  // = force at equilibrium
    if (b.cords)
      for (double F : b.cords->forces()) cord_force_max = std::max(cord_force_max, F);
    if (tension && !share_taken && disp >= share_disp) {
      // Interpolated to cord_share_strain between the two states around it (the explicit run
      // takes the first step past it, which is the same point within its dt).
      share_taken = true;
      const double w = disp > prev_disp ? (share_disp - prev_disp) / (disp - prev_disp) : 1.0;
      const double Fi = prev_force + w * (force - prev_force),
                   Ci = prev_cord + w * (cord - prev_cord);
      cord_share = Fi != 0 ? Ci / Fi : 0.0;
    }
    prev_disp = disp, prev_force = force, prev_cord = cord;
    c_time.push_back(t);
    c_disp.push_back(disp);
    c_force.push_back(force);
    c_cord.push_back(cord);
    c_support.push_back(support);
    if (series && t >= next_frame - 1e-9 * frame_dt) {
      write_vtu_frame(*series, b, conn, t);
      next_frame += frame_dt;
    }
  };
  // A load step that cannot be converged (KINSOL fails down to the smallest step) ends the
  // equilibrium path there: the curve up to the last converged state is returned with the
  // verdict newton_failure at the first output point not reached, so that a caller sees how far
  // the static curve is valid instead of no curve. Other failures (setup) still throw.
  fe::StaticStats ss;
  std::optional<fe::SimulationFailure> newton_failure;
  try {
    ss = fe::solve_static_path(model, opt, measure);
  } catch (const fe::SimulationFailure& f) {
    if (f.kind() != fe::SimulationFailure::Kind::time_step_too_small || c_time.size() < 2) throw;
    newton_failure = f;
  }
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

  Result r;
  std::vector<double> strain(c_disp.size()), stress(c_force.size());
  for (std::size_t i = 0; i < strain.size(); ++i) {
    strain[i] = c_disp[i] / b.gauge_length;
    stress[i] = c_force[i] / b.area0;
  }
  r.curve.columns = {{"strain", "strain", "-", strain},
                     {"stress", "stress", "MPa", stress},
                     {"force", "force", "N", c_force},
                     {"displacement", "displacement", "mm", c_disp},
                     {"time", "time", "ms", c_time}};
  if (tension)
    r.curve.columns.push_back({"cord_force", "force", "N", c_cord});
  else
    r.curve.columns.push_back({"support_force", "force", "N", c_support});
  // No inertia on the static path: the quasi-static check column is identically 0.
  r.curve.columns.push_back(
      {"kinetic_internal", "ratio", "-", std::vector<double>(c_time.size(), 0.0)});

  RunStats& st = r.stats;
  st.verdict = judge_quasi_static(strain, stress, {}, setup.max_strain);
  if (newton_failure) {
    // The first output point the path did not reach (output points at k * output_dt).
    const double t_fail =
        std::min(b.t_end, (std::floor(c_time.back() / opt.output_dt + 1e-9) + 1.0) * opt.output_dt);
    const double d_fail =
        tension ? 2.0 * b.prescribed_displacement(t_fail) : b.prescribed_displacement(t_fail);
    st.verdict.lose(QuasiStaticLoss::newton_failure, d_fail / b.gauge_length,
                    newton_failure->what());
  }
  // A tangent that is no longer positive definite: past a bifurcation or limit point the path
  // goes on as an unstable equilibrium (the fundamental path an implicit peer follows), which a
  // real specimen leaves.
  if (indefinite_at)
    st.verdict.lose(QuasiStaticLoss::tangent_indefinite, *indefinite_at,
                    "the tangent stiffness of the free DOFs is not positive definite: the "
                    "equilibrium path has passed a "
                    "bifurcation or limit point (the states past it are unstable)");
  st.solver = Solver::static_equilibrium;
  st.steps = newton_failure ? static_cast<long>(c_time.size()) - 1 : ss.steps;
  st.newton_iterations = ss.newton_iterations;
  st.step_cuts = ss.failed_steps;
  st.tangent_assemblies = ss.tangent_assemblies;
  st.wall_seconds = ss.wall_seconds;
  st.build_seconds = build_seconds;
  st.t_end = c_time.empty() ? 0.0 : c_time.back();
  st.cord_force_share = cord_share;
  st.cord_force_max = cord_force_max;
  st.volume_fraction = b.volume_fraction;
  st.reduced_density = b.reduced_density;
  st.cord_angle_deg = b.cord_angle_deg;
  st.hexes = b.rubber->size();
  st.cables = b.cords ? b.cords->size() : 0;
  st.nodes = model.nodes().size();
  st.cord_length = b.cord_length;
  st.rubber_volume = b.rubber_volume;
  st.area0 = b.area0;
  st.gauge_length = b.gauge_length;
  return r;
}

}  // namespace calib::specimens::detail

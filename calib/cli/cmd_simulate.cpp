// calib simulate <test> --params FILE: one virtual laboratory test ([KM07] §3-5, specimens/)
// for a material, written as a curve CSV (atomically) with optional VTU fields.
#include "calib/cli/command.hpp"
#include "calib/cli/progress.hpp"
#include "calib/io/atomic_file.hpp"
#include "calib/io/params.hpp"
#include "calib/io/error.hpp"
#include "specimens/curve_text.hpp"
#include "specimens/specimen.hpp"
#include "models/rubber_law.hpp"

#include <fmt/core.h>

#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace calib::cli {

namespace {
struct SimulateArgs {
  std::string test, params, vtu, out, cords, speed_mode = "fast", solver = "explicit",
                                             step = "global";
  std::optional<double> speed;
  int refine = 1;
  double tssfac = 0.9;
  double damping = 0.0;
  int points = 81;
  int threads = 0;
  double specimen_angle = 0.0;
  std::optional<double> cord_cut;
  std::optional<double> friction;
  std::optional<double> ramp_time;
  double test_speed = 0.0;  // mm/s
};

// The options of `calib simulate` into a.
void add_simulate_options(CLI::App& app, SimulateArgs& a) {
  app.add_option(
         "test", a.test,
         "tension_x | tension_y | compression_prism | compression_cylinder | drop_hammer | gas_gun")
      ->required();
  app.add_option("--params", a.params,
                 "material JSON: A1, A2, nu, cord_E, cord_area, cord_angle_deg")
      ->required();
  app.add_option("--out", a.out,
                 "write the curve CSV here (atomically) and its metadata <out>.json");
  app.add_option("--vtu", a.vtu,
                 "write a ParaView series (.pvd + .vtu frames) into this directory");
  app.add_option("--cords", a.cords, "cord placement: shared_node (paper) | embedded | none");
  app.add_option("--loading", a.speed_mode, "fast (smooth ramp, quasi-static) | paper (0.5 m/s)")
      ->check(CLI::IsMember({"fast", "paper"}));
  app.add_option("--solver", a.solver,
                 "explicit (central differences, the paper's) | static (Newton equilibrium path, "
                 "stick walls; quasi-static tests)")
      ->check(CLI::IsMember({"explicit", "static"}));
  app.add_option("--specimen-angle", a.specimen_angle,
                 "embedded cords: the specimen axis is cut at this angle (deg) from the tyre "
                 "direction of cord_angle_deg");
  app.add_option("--cord-cut-length", a.cord_cut,
                 "compression specimens: cords carry no force within this length (mm, along the "
                 "cord) of a cut lateral face "
                 "(default: one shared-node segment of the paper's prism, 7.79 mm; 0: only the "
                 "segments ending on a face)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--speed", a.speed, "override the loading / impact speed (m/s)");
  app.add_option("--friction", a.friction,
                 "compression specimens: Coulomb friction coefficient of the rigid walls (default "
                 "0.778, [KM07] section 5; 0: "
                 "frictionless)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--ramp-time", a.ramp_time,
                 "quasi-static tests: time (ms) of the smooth velocity ramp to --speed (default: "
                 "several bar-wave transits)")
      ->check(CLI::PositiveNumber);
  app.add_option("--test-speed", a.test_speed,
                 "quasi-static tests with Prony terms: the laboratory speed (mm/s) whose strain "
                 "rates the viscous history sees (default 0: the run's own speed)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--refine", a.refine, "divide every element size by this factor")
      ->check(CLI::PositiveNumber);
  app.add_option("--tssfac", a.tssfac, "time-step scale factor (0, 1]");
  app.add_option("--step-estimate", a.step,
                 "explicit stable step: global (Lanczos on the mesh, default) | element "
                 "(Flanagan-Belytschko bound) | "
                 "lsdyna (V / A_max, LS-DYNA's; needs --tssfac <= 0.5 for this element)")
      ->check(CLI::IsMember({"global", "element", "lsdyna"}));
  app.add_option("--mass-damping", a.damping,
                 "mass-proportional damping (1/ms), quasi-static only");
  app.add_option("--points", a.points, "curve points")->check(CLI::Range(2, 100000));
  app.add_option("--threads", a.threads,
                 "OpenMP threads for this run's element loops (explicit). Default 0: a "
                 "specimen-sized mesh (< 4096 "
                 "hexes) runs on one thread, safest on a busy machine; N >= 1 uses N threads "
                 "whatever the size "
                 "(on an idle 2-core machine 2 nearly halve the time; the curve is the same)")
      ->check(CLI::Range(0, 1024));
  app.footer(
      "Example:\n  calib simulate tension_x --params fits/out/table1/params.json --out "
      "out/tension_x.csv\n"
      "  calib simulate tension_y --params p.json --solver static --out out/tension_y_static.csv\n"
      "  calib simulate drop_hammer --params p.json --vtu out/hammer --json");
}

// The test's set-up (paper() or fast()) with the options' overrides.
specimens::Setup setup_from(const SimulateArgs& a, specimens::Test t) {
  using namespace calib::specimens;
  Setup s = a.speed_mode == "paper" ? Setup::paper(t) : Setup::fast(t);
  if (!a.cords.empty()) s.cords = placement_from_string(a.cords);
  if (a.speed) s.speed = *a.speed;
  s.specimen_angle_deg = a.specimen_angle;
  s.solver = a.solver == "static" ? Solver::static_equilibrium : Solver::explicit_dynamics;
  s.tssfac = a.tssfac;
  s.step_estimate = a.step == "element"  ? fe::StepEstimate::element_bound
                    : a.step == "lsdyna" ? fe::StepEstimate::lsdyna_face
                                         : fe::StepEstimate::global_lanczos;
  s.mass_damping = a.damping;
  s.output_points = a.points;
  if (a.cord_cut) s.cord_cut_length = *a.cord_cut;
  if (a.friction) s.friction = *a.friction;
  if (a.ramp_time) s.ramp_time = *a.ramp_time;
  s.test_speed = a.test_speed * 1e-3;  // mm/s -> mm/ms
  if (a.refine > 1) s = s.refined(a.refine);
  return s;
}

// Where the run stopped being quasi-static: {"strain", "reason", "detail"}.
nlohmann::json lost_json(const specimens::QuasiStaticVerdict& v) {
  return {{"strain", v.lost_at_strain}, {"reason", to_string(v.reason)}, {"detail", v.detail}};
}

// --out: the curve CSV and its metadata <out>.json (the set-up, the material, the run's
// statistics and, for a quasi-static test, the verdict).
void write_curve_files(const std::string& out, const specimens::Result& r,
                       const specimens::Setup& s, const models::MaterialSet& m, bool judged) {
  using namespace calib::specimens;
  const QuasiStaticVerdict& v = r.stats.verdict;
  io::write_file_atomically(out, curve_csv(r.curve));
  nlohmann::json meta{{"columns", curve_columns_json(r.curve)},
                      {"specimen", setup_json(s)},
                      {"synthetic", true},
                      {"simulated", true},
                      {"provenance", "calib simulate (virtual test, not a measurement)"},
                      {"parameters",
                       {{"A1", m.A1},
                        {"A2", m.A2},
                        {"nu", m.nu},
                        {"cord_E", m.cord_E},
                        {"cord_area", m.cord_area},
                        {"cord_angle_deg", m.cord_angle_deg},
                        {"rho0", m.rho0},
                        {"form", models::to_string(m.form)}}},
                      {"run", stats_json(r.stats)}};
  put_prony_parameters(meta["parameters"], m);
  if (judged) {
    nlohmann::json q{{"quasi_static", v.quasi_static}};
    if (!v.quasi_static) q["lost"] = lost_json(v);
    meta["quasi_static"] = q;
  }
  io::write_file_atomically(out + ".json", meta.dump(2) + "\n");
}

// The --json object: the set-up, the run's statistics, the verdict and the curve.
nlohmann::json result_json(const specimens::Result& r, const specimens::Setup& s, specimens::Test t,
                           bool judged) {
  using namespace calib::specimens;
  const QuasiStaticVerdict& v = r.stats.verdict;
  nlohmann::json j{{"ok", true},
                   {"test", to_string(t)},
                   {"setup", setup_json(s)},
                   {"stats", stats_json(r.stats)}};
  if (judged) {
    j["quasi_static"] = v.quasi_static;
    if (!v.quasi_static) j["quasi_static_lost"] = lost_json(v);
  }
  j["curve"] = curve_json(r.curve);
  return j;
}

// The human-readable summary on stderr: the solver's statistics, the files, the verdict.
void print_summary(const specimens::Result& r, const models::MaterialSet& m, const std::string& out,
                   bool judged) {
  using namespace calib::specimens;
  if (r.stats.solver == Solver::static_equilibrium) {
    fmt::print(stderr,
               "  {} load steps ({} cut), {} Newton iterations, {} tangents, {:.2f} s wall, r = "
               "{:.4f}\n",
               r.stats.steps, r.stats.step_cuts, r.stats.newton_iterations,
               r.stats.tangent_assemblies, r.stats.wall_seconds, r.stats.volume_fraction);
  } else {
    fmt::print(stderr,
               "  {} steps, {:.2f} s wall, energy error {:.2e}, KE/IE (excess) max {:.2e}, r = "
               "{:.4f}, rho = {:.4f} rho0\n",
               r.stats.steps, r.stats.wall_seconds, r.stats.energy_error,
               r.stats.kinetic_internal_max, r.stats.volume_fraction,
               r.stats.reduced_density / m.rho0);
  }
  if (!out.empty()) fmt::print(stderr, "  wrote {} (+ .json)\n", out);
  if (!judged) return;
  const QuasiStaticVerdict& v = r.stats.verdict;
  if (v.quasi_static)
    fmt::print(stderr, "  quasi-static: yes\n");
  else
    fmt::print(stderr,
               "  quasi-static: NO from strain {:.4g} ({}: {}); the curve past it is not a "
               "quasi-static response\n",
               v.lost_at_strain, to_string(v.reason), v.detail);
}

int run_simulate(const SimulateArgs& a, const CommonFlags& flags) {
  using namespace calib::specimens;
  const Test t = test_from_string(a.test);
  const models::MaterialSet m = io::read_material_params(a.params);
  const Setup s = setup_from(a, t);
  SimulateOptions opt;
  if (!a.vtu.empty()) opt.vtu_dir = a.vtu;
  opt.threads = a.threads;
  if (!flags.quiet && !flags.json)
    fmt::print(stderr,
               "simulate {}: {} x {} x {} elements, cords {}, speed {} m/s, {} solver ...\n",
               to_string(t), s.nx, s.ny, s.nz, to_string(s.cords), s.speed, a.solver);
  // Explicit runs report model time / end time every step; the static path reports nothing.
  ProgressBar bar(progress_wanted(flags), std::string("simulate ") + to_string(t));
  if (bar.enabled()) opt.progress = [&bar](double f) { bar.update(f); };
  Result r;
  try {
    r = simulate(m, s, opt);
    bar.finish();
  } catch (const fe::SimulationFailure& e) {
    bar.abort();
    if (flags.json)
      print_json({{"ok", false}, {"error", e.what()}, {"where", e.where()}, {"time_ms", e.time()}});
    else
      fmt::print(stderr, "simulate {}: simulation failed: {}\n", to_string(t), e.what());
    return static_cast<int>(kNotConverged);
  }
  // The quasi-static verdict (specimens::judge_quasi_static): impacts are dynamic, no verdict.
  const bool judged = !is_impact(t);
  if (!a.out.empty()) write_curve_files(a.out, r, s, m, judged);
  if (flags.json)
    print_json(result_json(r, s, t, judged));
  else if (!flags.quiet)
    print_summary(r, m, a.out, judged);
  return static_cast<int>(kOk);
}

}  // namespace

Action add_simulate(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  add_simulate_options(app, *a);
  return [a](const CommonFlags& flags) { return run_simulate(*a, flags); };
}

}  // namespace calib::cli

// calib fit-curve: Mooney-Rivlin A1, A2 directly from homogeneous test curves (no FE).
#include "calib/cli/cmd_fit_history.hpp"
#include "calib/cli/command.hpp"
#include "calib/cli/drucker_output.hpp"
#include "calib/fit/curve_fit.hpp"
#include "calib/io/atomic_file.hpp"
#include "calib/io/csv.hpp"
#include "calib/io/nominal.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace calib::cli {
namespace {

struct FitCurveArgs {
  std::vector<std::string> csv;
  std::vector<std::string> modes;
  std::vector<double> weights;
  std::vector<double> gauge_lengths, areas;  // force-displacement files (io/nominal.hpp)
  std::string method = "ceres";
  std::optional<double> nu;
  bool stable = false, nonneg = false, relative = false;
  std::vector<double> a1_bounds, a2_bounds, start;
  double max_stretch = std::numeric_limits<double>::infinity();
  double min_stretch = 0.0;
  std::string out;
  std::string definition, out_dir;  // the material-point history fit (cmd_fit_history.hpp)
};

// The i-th value of a per-curve option given 0 times (default), once (for all) or per curve.
template <class T>
T per_curve(const std::vector<T>& v, std::size_t i, std::size_t n, const T& fallback,
            const char* name) {
  if (v.empty()) return fallback;
  if (v.size() == 1) return v[0];
  if (v.size() != n)
    throw std::invalid_argument(fmt::format(
        "{} given {} times for {} CSV files: give it once or once per file", name, v.size(), n));
  return v[i];
}

// The fit's options: method, formulation, bounds and start.
fit::CurveFitOptions options_from(const FitCurveArgs& a) {
  fit::CurveFitOptions opt;
  if (a.method == "lsdyna")
    opt.method = fit::CurveFitOptions::Method::lsdyna;
  else if (a.method != "ceres")
    throw std::invalid_argument("--method must be lsdyna or ceres, not '" + a.method + "'");
  opt.nu = a.nu;
  opt.stable = a.stable;
  opt.relative = a.relative;
  if (a.nu && !(*a.nu > -1.0 && *a.nu < 0.5))
    throw std::invalid_argument("--nu must lie in (-1, 0.5)");
  if (a.nonneg) opt.lower[0] = opt.lower[1] = 0.0;
  auto bounds = [&](const std::vector<double>& b, int k, const char* name) {
    if (b.empty()) return;
    if (b.size() != 2)
      throw std::invalid_argument(fmt::format("{} takes two values: lower,upper", name));
    opt.lower[k] = b[0];
    opt.upper[k] = b[1];
  };
  bounds(a.a1_bounds, 0, "--A1-bounds");
  bounds(a.a2_bounds, 1, "--A2-bounds");
  if (!a.start.empty()) {
    if (a.start.size() != 2) throw std::invalid_argument("--start takes two values: A1,A2");
    opt.start[0] = a.start[0];
    opt.start[1] = a.start[1];
  }
  return opt;
}

// CSV file i as a nominal stretch-stress curve with its fit mode and weight, inside the stretch
// window; `conversion` receives the metadata's conversion record.
fit::CurveData read_curve_data(const FitCurveArgs& a, std::size_t i, nlohmann::json& conversion) {
  const std::size_t n = a.csv.size();
  io::NominalSpec ns;
  std::string mode_name = per_curve<std::string>(a.modes, i, n, "", "--mode");
  if (!mode_name.empty()) ns.mode = mode_name;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (const double g = per_curve<double>(a.gauge_lengths, i, n, nan, "--gauge-length");
      !std::isnan(g))
    ns.gauge_length_mm = g;
  if (const double ar = per_curve<double>(a.areas, i, n, nan, "--area"); !std::isnan(ar))
    ns.area_mm2 = ar;
  // Test-machine files (force-displacement, true stress-strain) become nominal here.
  const io::Curve c = io::read_nominal_curve(a.csv[i], ns);
  fit::CurveData d;
  d.label = a.csv[i];
  // read_nominal_curve has checked that a metadata "mode" is a string.
  if (mode_name.empty()) mode_name = c.meta.value("mode", std::string("uniaxial"));
  // make-synthetic and lab metadata say which way the uniaxial test went; the fit mode is
  // uniaxial.
  const std::string fit_mode =
      io::is_uniaxial_mode(mode_name) ? std::string("uniaxial") : mode_name;
  if (!models::parse_mode(fit_mode, d.mode)) {
    const std::string where = a.modes.empty()
                                  ? (c.meta_path.empty() ? a.csv[i] : c.meta_path + ": /mode")
                                  : a.csv[i] + ": --mode";
    throw std::invalid_argument(
        where + ": mode '" + mode_name +
        "' is not uniaxial (uniaxial_tension, uniaxial_compression), equibiaxial or planar");
  }
  d.weight = per_curve<double>(a.weights, i, n, 1.0, "--weight");
  if (!(d.weight > 0.0)) throw std::invalid_argument(a.csv[i] + ": --weight must be positive");
  const std::vector<double> lambda = c.stretch();
  for (std::size_t k = 0; k < lambda.size(); ++k) {
    if (lambda[k] <= 0.0)
      throw io::InputError(
          a.csv[i], k < c.lines.size() ? c.lines[k] : 0, io::column_field(c.x_name, c.x_column),
          io::InputRule::bad_conversion,
          fmt::format("stretch {} is not positive (nominal strain <= -100 %)", lambda[k]));
    if (lambda[k] > a.max_stretch || lambda[k] < a.min_stretch) continue;
    d.stretch.push_back(lambda[k]);
    d.stress.push_back(c.y[k]);
  }
  if (d.stretch.size() < 2)
    throw std::invalid_argument(a.csv[i] + ": fewer than 2 points inside the stretch window");
  conversion = c.meta.value("conversion", nlohmann::json::array());
  return d;
}

// The result object (--json, --out): constants, R^2 by mode, per-curve statistics, Drucker.
nlohmann::json result_json(const FitCurveArgs& a, const std::vector<fit::CurveData>& curves,
                           const std::vector<nlohmann::json>& conversions,
                           const fit::CurveFitResult& r, const models::DruckerReport& dr) {
  nlohmann::json j;
  j["A1"] = r.A1;
  j["A2"] = r.A2;
  j["method"] = a.method;
  j["formulation"] = a.nu ? fmt::format("MAT_027 compressible, PR {}", *a.nu) : "incompressible";
  nlohmann::json r2 = nlohmann::json::object(), per = nlohmann::json::array();
  for (std::size_t i = 0; i < curves.size(); ++i) {
    std::string key = models::to_string(curves[i].mode);
    for (int dup = 2; r2.contains(key); ++dup)
      key = fmt::format("{}#{}", models::to_string(curves[i].mode), dup);
    r2[key] = r.r2[i];
    per.push_back({{"file", curves[i].label},
                   {"mode", models::to_string(curves[i].mode)},
                   {"points", curves[i].stretch.size()},
                   {"stretch_range", {curves[i].stretch.front(), curves[i].stretch.back()}},
                   {"weight", curves[i].weight},
                   {"conversion", conversions[i]},
                   {"r2", r.r2[i]},
                   {"rms_MPa", r.rms[i]}});
  }
  j["r2"] = r2;
  j["curves"] = per;
  j["cost"] = r.cost;
  j["iterations"] = r.iterations;
  j["converged"] = r.converged;
  j["solver_message"] = r.message;
  j["drucker"] = drucker_to_json(dr);
  j["units"] = "MPa";
  return j;
}

// The human-readable result on stdout.
void print_text(const FitCurveArgs& a, const std::string& formulation,
                const std::vector<fit::CurveData>& curves,
                const std::vector<nlohmann::json>& conversions, const fit::CurveFitResult& r,
                const models::DruckerReport& dr) {
  fmt::print("fit-curve ({}, {}): A1 = {:.6g} MPa, A2 = {:.6g} MPa  (mu0 = {:.6g} MPa)\n", a.method,
             formulation, r.A1, r.A2, 2.0 * (r.A1 + r.A2));
  for (std::size_t i = 0; i < curves.size(); ++i)
    fmt::print(
        "  {:<12} {:<40} {:3d} points, stretch {:.3g}..{:.3g}: R^2 = {:.5f}, rms = {:.4g} MPa\n",
        models::to_string(curves[i].mode), curves[i].label, curves[i].stretch.size(),
        curves[i].stretch.front(), curves[i].stretch.back(), r.r2[i], r.rms[i]);
  for (std::size_t i = 0; i < curves.size(); ++i)
    for (const auto& cv : conversions[i])
      fmt::print("  {}: {} -> {}: {}\n", curves[i].label, cv.value("column", std::string()),
                 cv.value("to", std::string()), cv.value("rule", std::string()));
  print_drucker_text(dr);
  if (!a.out.empty()) fmt::print("  written: {}\n", a.out);
}

int run(const FitCurveArgs& a, const CommonFlags& flags) {
  if (!a.definition.empty()) {
    if (!a.csv.empty())
      throw std::invalid_argument("--definition names the curves itself: give no CSV files");
    return run_history_definition(a.definition, a.out_dir, flags);
  }
  if (a.csv.empty()) throw std::invalid_argument("give CSV files or --definition");
  if (!a.out_dir.empty()) throw std::invalid_argument("--out-dir goes with --definition");
  const fit::CurveFitOptions opt = options_from(a);
  std::vector<fit::CurveData> curves;
  std::vector<nlohmann::json> conversions(a.csv.size());
  for (std::size_t i = 0; i < a.csv.size(); ++i)
    curves.push_back(read_curve_data(a, i, conversions[i]));

  const fit::CurveFitResult r = fit::fit_mooney_rivlin(curves, opt);
  const models::DruckerReport dr = models::drucker_mooney_rivlin(r.A1, r.A2);
  const nlohmann::json j = result_json(a, curves, conversions, r, dr);
  if (!a.out.empty()) io::write_file_atomically(a.out, j.dump(2) + "\n");
  if (flags.json)
    print_json(j);
  else if (!flags.quiet)
    print_text(a, j["formulation"].get<std::string>(), curves, conversions, r, dr);
  return r.converged ? kOk : kNotConverged;
}

}  // namespace

Action add_fit_curve(CLI::App& app) {
  auto a = std::make_shared<FitCurveArgs>();
  app.add_option("csv", a->csv,
                 "curve files: stretch, nominal or true strain, or displacement; nominal or true "
                 "stress, or force "
                 "(README: Input curves: accepted forms)")
      ->check(CLI::ExistingFile);
  app.add_option("--definition", a->definition,
                 "a law with Prony terms fitted to measured time-stretch-stress histories at the "
                 "material point (fits/vhb4910.json; calib/fit/history_definition.hpp)")
      ->check(CLI::ExistingFile);
  app.add_option("--out-dir", a->out_dir,
                 "with --definition: write the report here instead of the definition's folder");
  app.add_option("--mode", a->modes,
                 "uniaxial|equibiaxial|planar, once for all files or once per file (default: the "
                 "metadata's mode, else uniaxial)")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--method", a->method,
                 "lsdyna: LS-DYNA's linear least squares (uniaxial); ceres: joint fit (default)");
  app.add_option("--weight", a->weights, "residual weight, once for all files or once per file")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--gauge-length", a->gauge_lengths,
                 "gauge length L0 (mm) for a displacement column, once for all files or once per "
                 "file (default: the "
                 "metadata's specimen.gauge_length_mm)")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::PositiveNumber);
  app.add_option("--area", a->areas,
                 "initial cross-section A0 (mm^2) for a force column, once for all files or once "
                 "per file (default: the "
                 "metadata's specimen.area_mm2)")
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::PositiveNumber);
  app.add_option(
      "--nu", a->nu,
      "fit the compressible MAT_027 responses at this Poisson ratio (default: incompressible)");
  app.add_flag("--stable", a->stable,
               "constrain A1, A2 to Drucker-stable constants (stable for nominal strain -0.9..9)");
  app.add_flag("--nonneg", a->nonneg, "bounds A1 >= 0, A2 >= 0");
  app.add_option("--A1-bounds", a->a1_bounds, "lower,upper bound of A1 (MPa)")->delimiter(',');
  app.add_option("--A2-bounds", a->a2_bounds, "lower,upper bound of A2 (MPa)")->delimiter(',');
  app.add_option("--start", a->start, "initial A1,A2 (MPa) for the ceres method")->delimiter(',');
  app.add_flag("--relative", a->relative, "residuals relative to the measured stress");
  app.add_option("--max-stretch", a->max_stretch, "use only points with stretch <= this");
  app.add_option("--min-stretch", a->min_stretch, "use only points with stretch >= this");
  app.add_option("--out", a->out, "also write the result JSON to this file");
  app.footer(
      "Example:\n  calib fit-curve --method lsdyna experiments/treloar/uniaxial.csv\n"
      "  calib fit-curve --mode uniaxial experiments/treloar/uniaxial.csv --mode equibiaxial "
      "experiments/treloar/equibiaxial.csv --json\n"
      "  calib fit-curve --gauge-length 75 --area 200 lab/force_displacement.csv   (README: Input "
      "curves)\n"
      "  calib fit-curve --definition fits/vhb4910.json   (rate-dependent, docs/vhb4910.md)");
  return [a](const CommonFlags& f) { return run(*a, f); };
}

}  // namespace calib::cli

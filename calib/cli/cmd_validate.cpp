// calib validate plate-impact --params FILE: the validation event of [KM07] section 7 (tyre
// ribbon at 30 deg / 135 m/s on a clamped 2024 aluminium plate, specimens/plate_impact.hpp),
// written as DIR/report.md (paper side by side, formulations.md table 9 rows 30-60),
// energies.csv, strains.csv, energies.svg, strains.svg, result.json and VTU frames.
// The SVG plots are drawn here because specimens may not depend on calib/fit.
#include "calib/cli/command.hpp"
#include "calib/fit/svg.hpp"
#include "calib/io/atomic_file.hpp"
#include "calib/io/params.hpp"
#include "specimens/plate_impact.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace calib::cli {

namespace {

struct ValidateArgs {
  std::string which, params, out = "out/validate/plate-impact";
  std::optional<double> velocity, friction, tssfac, t_end;
  std::string plane = "width", aim = "trajectory";
  std::optional<double> penalty_scale;
  bool no_vtu = false;
};

std::vector<double> scaled(const std::vector<double>& v, double f) {
  std::vector<double> o(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) o[k] = f * v[k];
  return o;
}

void write_plots(const specimens::PlateImpactResult& r, const std::filesystem::path& dir) {
  const auto& H = r.history;
  std::vector<double> t(H.t.size());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = H.t[k] - r.first_contact;
  io::write_file_atomically(
      dir / "energies.svg",
      fit::svg_plot({.title = "Energy partition (cf. [KM07] Fig. 16)", .xlabel = "time from first contact [ms]", .ylabel = "energy [J]"},
                    {{"projectile KE", t, scaled(H.ke_ribbon, 1e-3)},
                     {"plate KE (incl. rotary)", t, scaled(H.ke_plate, 1e-3)},
                     {"projectile deformation", t, scaled(H.ie_ribbon, 1e-3)},
                     {"plate deformation", t, scaled(H.ie_plate, 1e-3)},
                     {"sliding", t, scaled(H.sliding, 1e-3)},
                     {"hourglass", t, scaled(H.hourglass, 1e-3)},
                     {"total", t, scaled(H.total, 1e-3)}}));
  io::write_file_atomically(
      dir / "strains.svg",
      fit::svg_plot({.title = "Distal gauge strains (cf. [KM07] Fig. 17b)", .xlabel = "time from first contact [ms]", .ylabel = "strain"},
                    {{"SG1 (x, centre)", t, H.sg[0]},
                     {"SG2 (y, centre)", t, H.sg[1]},
                     {"SG3 (x, 100.75 mm from edge)", t, H.sg[2]},
                     {"SG4 (y, 100.75 mm from edge)", t, H.sg[3]}}));
  io::write_file_atomically(
      dir / "contact_force.svg",
      fit::svg_plot({.title = "Total contact force on the ribbon", .xlabel = "time from first contact [ms]", .ylabel = "force [N]"},
                    {{"|sum of contact forces|", t, H.contact_force}}));
}

}  // namespace

Action add_validate(CLI::App& app) {
  auto a = std::make_shared<ValidateArgs>();
  app.add_option("case", a->which, "validation case: plate-impact ([KM07] section 7)")
      ->required()
      ->check(CLI::IsMember({"plate-impact"}));
  app.add_option("--params", a->params, "material JSON (calib fit's params.json): A1, A2, nu, cord_E, cord_area")->required();
  app.add_option("--velocity", a->velocity, "impact velocity, m/s (paper: 135; also 95, 75, 55 in section 7.4.1)");
  app.add_option("--friction", a->friction, "Coulomb friction coefficient (paper: 0.778; 0.6 and 0.95 in section 7.4.2)");
  app.add_option("--tssfac", a->tssfac, "time-step scale factor (default 0.45 = half LS-DYNA's 0.9, section 7.2)");
  app.add_option("--t-end", a->t_end, "end time, ms (default 3.5, Fig. 16)");
  app.add_option("--plane", a->plane, "ribbon axis in the plane of incidence besides the long one: width (default) | depth")
      ->check(CLI::IsMember({"width", "depth"}));
  app.add_option("--aim", a->aim, "trajectory (centroid's flight line through the plate centre, default) | over-centre")
      ->check(CLI::IsMember({"trajectory", "over-centre"}));
  app.add_option("--penalty-scale", a->penalty_scale, "contact penalty factor on SLSFAC 0.1 (default: the model's)");
  app.add_option("--out", a->out, "output directory (report.md, energies.csv, strains.csv, *.svg, result.json, vtu/)");
  app.add_flag("--no-vtu", a->no_vtu, "skip the VTU frames");
  app.footer("Example:\n  calib validate plate-impact --params fits/out/table1/params.json --out out/validate --json");
  return [a](const CommonFlags& flags) {
    const models::MaterialSet m = io::read_material_params(a->params);
    specimens::PlateImpactSetup s = specimens::PlateImpactSetup::paper();
    if (a->velocity) s.velocity = *a->velocity;
    if (a->friction) s.friction = *a->friction;
    if (a->tssfac) s.tssfac = *a->tssfac;
    if (a->t_end) s.t_end = *a->t_end;
    s.plane = a->plane == "depth" ? specimens::ImpactPlane::depth : specimens::ImpactPlane::width;
    s.aim = a->aim == "over-centre" ? specimens::PlateImpactSetup::Aim::over_centre : specimens::PlateImpactSetup::Aim::trajectory;
    if (a->penalty_scale) s.penalty_scale = *a->penalty_scale;
    const std::filesystem::path dir(a->out);
    specimens::PlateImpactRunOptions opt;
    if (!a->no_vtu) opt.vtu_dir = dir / "vtu";
    const bool talk = !flags.quiet && !flags.json;
    if (talk) {
      fmt::print(stderr, "validate plate-impact: {} m/s at {} deg, mu {}, TSSFAC {}, {} ms ...\n", s.velocity, s.angle_deg, s.friction,
                 s.tssfac, s.t_end);
      opt.progress = [](double t, long steps) { fmt::print(stderr, "  t = {:.2f} ms, {} steps\r", t, steps); };
    }
    specimens::PlateImpactResult r;
    try {
      r = specimens::run_plate_impact(m, s, opt);
    } catch (const fe::SimulationFailure& e) {
      if (flags.json) print_json({{"ok", false}, {"error", e.what()}, {"where", e.where()}, {"time_ms", e.time()}});
      else fmt::print(stderr, "validate plate-impact: simulation failed: {}\n", e.what());
      return static_cast<int>(kNotConverged);
    }
    const std::string report = specimens::plate_impact_report(r);
    io::write_file_atomically(dir / "report.md", report);
    io::write_file_atomically(dir / "energies.csv", specimens::plate_impact_energy_csv(r));
    io::write_file_atomically(dir / "strains.csv", specimens::plate_impact_strain_csv(r));
    write_plots(r, dir);
    nlohmann::json j = specimens::plate_impact_json(r);
    j["ok"] = true;
    io::write_file_atomically(dir / "result.json", j.dump(2) + "\n");
    if (flags.json) print_json(j);
    else if (!flags.quiet) fmt::print(stderr, "\n{}\nwrote {}/report.md (+ csv, svg, json, vtu)\n", report, dir.string());
    return static_cast<int>(kOk);
  };
}

}  // namespace calib::cli

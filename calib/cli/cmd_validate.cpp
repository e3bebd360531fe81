// calib validate plate-impact --params FILE: the validation event of [KM07] section 7 (tyre
// ribbon at 30 deg / 135 m/s on a clamped 2024 aluminium plate, validation/plate_impact.hpp),
// written as DIR/report.md (paper side by side, docs/theory.md table 9 rows 30-60), report.html
// (the same with the plots inline, calib/io/html.hpp), energies.csv, strains.csv, energies,
// strains and contact_force as .svg and .png, result.json and VTU frames.
// The plots are drawn here because specimens may not depend on calib/fit.
//
// calib validate plate-impact --study velocity|friction|all: the runs of section 7.4 (55, 75,
// 95, 135 m/s at mu 0.778; mu 0.6, 0.778, 0.95 at 135 m/s) into DIR/study_<kind>/ with a
// study.md table beside the paper's statements, study.json and each run's report/result.
//
// calib validate full-scale --params FILE: section 8's fragment (425 x 100 x 28 mm, 1.335 kg,
// 7 cord layers, cords scaled by beta of Eq. 6 as calib scale-cords computes it) at 114 m/s and
// 30 deg on an ASSUMED flat clamped 600 x 400 x 2 mm panel (PlateImpactSetup::full_scale()).
//
// calib validate impact-split --params FILE: for a material with Prony terms, the drop hammer's
// and the gas gun's load over the static one split into inertia and rate at 4, 6, 8, 10 mm
// (calib/fit/rate_split.hpp), written as DIR/impact_split.md and DIR/result.json.
//
// Every single run also writes DIR/<case>.k, the LS-DYNA keyword deck of the same model
// (decks/decks.hpp lsdyna_plate_impact_deck), so that its figures can be checked in LS-DYNA;
// --deck-only writes that deck and stops before the simulation.
#include "calib/cli/command.hpp"
#include "calib/cli/progress.hpp"
#include "calib/fit/cord_scaling.hpp"
#include "calib/fit/plot.hpp"
#include "calib/fit/rate_split.hpp"
#include "calib/io/atomic_file.hpp"
#include "calib/io/error.hpp"
#include "calib/io/html.hpp"
#include "calib/io/params.hpp"
#include "decks/decks.hpp"
#include "validation/full_scale.hpp"
#include "validation/plate_impact.hpp"
#include "validation/plate_impact_report.hpp"
#include "validation/plate_impact_study.hpp"

#include <fmt/core.h>

#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace calib::cli {

namespace {

struct ValidateArgs {
  std::string which, params, out = "out/validate/plate-impact";
  std::optional<double> velocity, friction, tssfac, t_end;
  // Degrees between the ribbon's long axis (= its velocity) and the plate; unset: the case's own
  // (30, PlateImpactSetup::angle_deg). [KM07]'s "(0, 0, 30 deg)" read the other way (30 deg to
  // the plate normal) is --angle 60 (docs/validation-plate-impact.md, "Impact angle").
  std::optional<double> angle;
  // Unset: the case's own orientation (plate-impact: width, PlateImpactSetup::paper(); full-scale:
  // depth, full_scale()), so that `calib validate full-scale` runs the fragment flat face down as
  // its setup and the [validation] test do (docs/validation-plate-impact.md, "Full-scale case").
  std::optional<std::string> plane;
  std::string aim = "trajectory";
  std::optional<double> penalty_scale;
  int ribbon_refine = 1;
  std::string study;
  bool no_vtu = false;
  bool deck_only = false;
};

// Process CPU seconds (the machine is shared: wall time alone says little).
double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::vector<double> scaled(const std::vector<double>& v, double f) {
  std::vector<double> o(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) o[k] = f * v[k];
  return o;
}

// Writes the plots (.svg and .png each) and returns them as report.html's figures.
std::vector<io::HtmlFigure> write_plots(const specimens::PlateImpactResult& r,
                                        const std::filesystem::path& dir) {
  const auto& H = r.history;
  std::vector<double> t(H.t.size());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = H.t[k] - r.first_contact;
  std::vector<fit::WrittenPlot> plots;
  plots.push_back(fit::write_plot_files(dir / "energies",
                                        {.title = "Energy partition (cf. [KM07] Fig. 16)",
                                         .xlabel = "time from first contact [ms]",
                                         .ylabel = "energy [J]"},
                                        {{"projectile KE", t, scaled(H.ke_ribbon, 1e-3)},
                                         {"plate KE (incl. rotary)", t, scaled(H.ke_plate, 1e-3)},
                                         {"projectile deformation", t, scaled(H.ie_ribbon, 1e-3)},
                                         {"plate deformation", t, scaled(H.ie_plate, 1e-3)},
                                         {"sliding", t, scaled(H.sliding, 1e-3)},
                                         {"hourglass", t, scaled(H.hourglass, 1e-3)},
                                         {"total", t, scaled(H.total, 1e-3)}}));
  plots.push_back(fit::write_plot_files(dir / "strains",
                                        {.title = "Distal gauge strains (cf. [KM07] Fig. 17b)",
                                         .xlabel = "time from first contact [ms]",
                                         .ylabel = "strain"},
                                        {{"SG1 (x, centre)", t, H.sg[0]},
                                         {"SG2 (y, centre)", t, H.sg[1]},
                                         {"SG3 (x, 100.75 mm from edge)", t, H.sg[2]},
                                         {"SG4 (y, 100.75 mm from edge)", t, H.sg[3]}}));
  plots.push_back(fit::write_plot_files(dir / "contact_force",
                                        {.title = "Total contact force on the ribbon",
                                         .xlabel = "time from first contact [ms]",
                                         .ylabel = "force [N]"},
                                        {{"|sum of contact forces|", t, H.contact_force}}));
  std::vector<io::HtmlFigure> figures;
  for (const auto& p : plots) figures.push_back(fit::html_figure(p));
  return figures;
}

// The options of `calib validate` into a.
void add_validate_options(CLI::App& app, ValidateArgs& a) {
  app.add_option("case", a.which,
                 "validation case: plate-impact ([KM07] section 7) | full-scale (section 8, "
                 "assumed flat panel) | impact-split (drop hammer and gas gun: static, inertia "
                 "and rate parts of the load; needs Prony terms)")
      ->required()
      ->check(CLI::IsMember({"plate-impact", "full-scale", "impact-split"}));
  app.add_option("--study", a.study,
                 "plate-impact: run the section 7.4 study instead: velocity | friction | all")
      ->check(CLI::IsMember({"velocity", "friction", "all"}));
  app.add_option("--params", a.params,
                 "material JSON (calib fit's params.json): A1, A2, nu, cord_E, cord_area")
      ->required();
  app.add_option("--velocity", a.velocity,
                 "impact velocity, m/s (paper: 135; also 95, 75, 55 in section 7.4.1)");
  app.add_option(
      "--angle", a.angle,
      "impact angle between the ribbon's long axis (= velocity) and the plate, deg, 0 < angle <= "
      "90 (default 30: "
      "[KM07]'s (0, 0, 30 deg) read as 30 deg to the plate; 60 = 30 deg to the plate normal)");
  app.add_option("--friction", a.friction,
                 "Coulomb friction coefficient (paper: 0.778; 0.6 and 0.95 in section 7.4.2)");
  app.add_option("--tssfac", a.tssfac,
                 "time-step scale factor (default 0.45 = half LS-DYNA's 0.9, section 7.2)");
  app.add_option("--t-end", a.t_end, "end time, ms (default 3.5, Fig. 16)");
  app.add_option("--plane", a.plane,
                 "ribbon axis in the plane of incidence besides the long one: width | depth "
                 "(default: plate-impact width, "
                 "full-scale depth = flat face down)")
      ->check(CLI::IsMember({"width", "depth"}));
  app.add_option(
         "--aim", a.aim,
         "trajectory (centroid's flight line through the plate centre, default) | over-centre")
      ->check(CLI::IsMember({"trajectory", "over-centre"}));
  app.add_option("--penalty-scale", a.penalty_scale,
                 "contact penalty factor on SLSFAC 0.1 (default: the model's)");
  app.add_option("--ribbon-refine", a.ribbon_refine,
                 "plate-impact: n x finer ribbon hexes along each axis, same cord lines (mesh "
                 "sensitivity; default 1 = Fig. 11)")
      ->check(CLI::Range(1, 4));
  app.add_option("--out", a.out,
                 "output directory (report.md, report.html, energies.csv, strains.csv, *.svg, "
                 "*.png, result.json, vtu/)");
  app.add_flag("--no-vtu", a.no_vtu, "skip the VTU frames");
  app.add_flag("--deck-only", a.deck_only,
               "write only DIR/<case>.k, the LS-DYNA keyword deck of this run (written with every "
               "run), and stop");
  app.footer(
      "Examples:\n  calib validate plate-impact --params fits/out/table1/params.json --out "
      "out/validate --json\n"
      "  calib validate plate-impact --params P.json --study all --out out/validate   (section "
      "7.4, 7 runs)\n"
      "  calib validate plate-impact --params P.json --angle 60 --out out/validate-60 (30 deg to "
      "the plate normal)\n"
      "  calib validate full-scale --params P.json --out out/validate/full-scale      (section 8)\n"
      "  calib validate impact-split --params fits/out/table1_rate/params.json --out "
      "out/validate/impact-split\n"
      "  calib validate plate-impact --params P.json --deck-only --out decks        "
      "(decks/plate_impact.k for LS-DYNA)");
}

// Options first (exit 2 before anything is read or written). !(x > 0) also refuses NaN.
void check_options(const ValidateArgs& a) {
  if (a.angle && !(*a.angle > 0.0 && *a.angle <= 90.0))
    throw std::invalid_argument(
        fmt::format("--angle {} is out of range: it must satisfy 0 < angle <= 90 (degrees "
                    "between the ribbon's long axis and the plate)",
                    *a.angle));
  if (a.deck_only && !a.study.empty())
    throw std::invalid_argument(
        "--deck-only writes the deck of one run: it does not combine with --study");
}

// The case's set-up (paper() or full_scale()) with the options' overrides.
specimens::PlateImpactSetup setup_from(const ValidateArgs& a, bool full) {
  specimens::PlateImpactSetup s =
      full ? specimens::PlateImpactSetup::full_scale() : specimens::PlateImpactSetup::paper();
  if (a.velocity) s.velocity = *a.velocity;
  if (a.friction) s.friction = *a.friction;
  if (a.angle) s.angle_deg = *a.angle;
  if (a.tssfac) s.tssfac = *a.tssfac;
  if (a.t_end) s.t_end = *a.t_end;
  if (a.plane)
    s.plane = *a.plane == "depth" ? specimens::ImpactPlane::depth : specimens::ImpactPlane::width;
  s.aim = a.aim == "over-centre" ? specimens::PlateImpactSetup::Aim::over_centre
                                 : specimens::PlateImpactSetup::Aim::trajectory;
  if (a.penalty_scale) s.penalty_scale = *a.penalty_scale;
  if (a.ribbon_refine > 1) s = s.ribbon_refined(a.ribbon_refine);
  return s;
}

// One study (section 7.4.1 velocity or 7.4.2 friction) into DIR/study_<kind>/: each run's report,
// energies and result, study.md / .html / .json. Returns study.json's object with the failed runs.
nlohmann::json run_study(const char* kind, const models::MaterialSet& m,
                         const specimens::PlateImpactSetup& s, const std::filesystem::path& dir,
                         const CommonFlags& flags) {
  const bool talk = !flags.quiet && !flags.json;
  const auto study =
      std::string(kind) == "velocity" ? specimens::Study::velocity : specimens::Study::friction;
  const std::filesystem::path sdir = dir / fmt::format("study_{}", kind);
  std::vector<specimens::PlateImpactResult> runs;
  std::vector<double> cpu;
  std::vector<std::string> failed;
  const auto setups = specimens::plate_impact_study_setups(study, s);
  // One bar over the whole study: run k of n at model time t counts (k + t / t_end) / n.
  ProgressBar bar(progress_wanted(flags), fmt::format("validate --study {}", kind));
  for (std::size_t k = 0; k < setups.size(); ++k) {
    const auto& su = setups[k];
    const std::string label = fmt::format("v{:03.0f}_mu{:.3f}", su.velocity, su.friction);
    if (talk)
      bar.print_line(fmt::format("validate plate-impact --study {}: {} m/s, mu {} ...", kind,
                                 su.velocity, su.friction));
    specimens::PlateImpactRunOptions sopt;
    if (bar.enabled())
      sopt.progress = [&bar, k, n = setups.size(), t_end = su.t_end](double t, long) {
        bar.update((static_cast<double>(k) + t / t_end) / static_cast<double>(n));
      };
    const double c0 = cpu_now();
    try {
      runs.push_back(specimens::run_plate_impact(m, su, sopt));
    } catch (const fe::SimulationFailure& e) {
      // A failed run (e.g. the energy-balance check) is a result of the study: keep going
      // and list it under the table rather than lose the other runs.
      failed.push_back(fmt::format("- {} m/s, mu {}: {} (at {:.3f} ms, {})", su.velocity,
                                   su.friction, e.what(), e.time(), e.where()));
      if (talk) bar.print_line(fmt::format("  failed: {}", e.what()));
      continue;
    }
    cpu.push_back(cpu_now() - c0);
    io::write_file_atomically(sdir / label / "report.md",
                              specimens::plate_impact_report(runs.back()));
    io::write_file_atomically(sdir / label / "energies.csv",
                              specimens::plate_impact_energy_csv(runs.back()));
    nlohmann::json rj = specimens::plate_impact_json(runs.back());
    rj["cpu_s"] = cpu.back();
    io::write_file_atomically(sdir / label / "result.json", rj.dump(2) + "\n");
    if (talk)
      bar.print_line(
          fmt::format("  wall {:.1f} s, CPU {:.1f} s", runs.back().wall_seconds, cpu.back()));
  }
  bar.finish();
  std::string md = specimens::plate_impact_study_md(study, runs, cpu);
  if (!failed.empty()) {
    md += "\n## Runs that failed (not in the table)\n\n";
    for (const auto& f : failed) md += f + "\n";
  }
  io::write_file_atomically(sdir / "study.md", md);
  io::write_file_atomically(sdir / "study.html",
                            io::html_report(fmt::format("Validation study: {}", kind), md, {}));
  nlohmann::json sj = specimens::plate_impact_study_json(study, runs);
  for (std::size_t k = 0; k < cpu.size(); ++k) sj["runs"][k]["cpu_s"] = cpu[k];
  io::write_file_atomically(sdir / "study.json", sj.dump(2) + "\n");
  sj["failed"] = failed;
  if (talk) fmt::print(stderr, "\n{}\nwrote {}/study.md\n", md, sdir.string());
  return sj;
}

// The single run of the case into dir: report.md / .html, CSVs, plots, result.json, VTU frames.
int run_single(const ValidateArgs& a, const models::MaterialSet& m,
               const specimens::PlateImpactSetup& s, const fit::CordScaling& cs,
               const std::filesystem::path& dir, const std::filesystem::path& deck_path,
               const CommonFlags& flags) {
  const bool full = a.which == "full-scale";
  const bool talk = !flags.quiet && !flags.json;
  specimens::PlateImpactRunOptions opt;
  if (!a.no_vtu) opt.vtu_dir = dir / "vtu";
  if (talk)
    fmt::print(stderr, "validate {}: {} m/s at {} deg to the plate, mu {}, TSSFAC {}, {} ms ...\n",
               a.which, s.velocity, s.angle_deg, s.friction, s.tssfac, s.t_end);
  // On a terminal only (a "t = .. ms\r" line would go into logs and pipes as well).
  ProgressBar bar(progress_wanted(flags), "validate " + a.which);
  if (bar.enabled())
    opt.progress = [&bar, t_end = s.t_end](double t, long) { bar.update(t / t_end); };
  specimens::PlateImpactResult r;
  const double c0 = cpu_now();
  try {
    r = specimens::run_plate_impact(m, s, opt);
    bar.finish();
  } catch (const fe::SimulationFailure& e) {
    bar.abort();
    if (flags.json)
      print_json({{"ok", false}, {"error", e.what()}, {"where", e.where()}, {"time_ms", e.time()}});
    else
      fmt::print(stderr, "validate plate-impact: simulation failed: {}\n", e.what());
    return static_cast<int>(kNotConverged);
  }
  const double cpu = cpu_now() - c0;
  const std::string report =
      full ? specimens::full_scale_report(r, cs.beta, cpu) : specimens::plate_impact_report(r);
  io::write_file_atomically(dir / "report.md", report);
  io::write_file_atomically(dir / "energies.csv", specimens::plate_impact_energy_csv(r));
  io::write_file_atomically(dir / "strains.csv", specimens::plate_impact_strain_csv(r));
  io::write_file_atomically(
      dir / "report.html",
      io::html_report(full ? "Validation: full-scale fragment" : "Validation: plate impact", report,
                      write_plots(r, dir)));
  nlohmann::json j = specimens::plate_impact_json(r);
  j["ok"] = true;
  j["cpu_s"] = cpu;
  if (full) j["cord_beta"] = cs.beta, j["cord_area_mm2"] = m.cord_area;
  j["lsdyna_deck"] = deck_path.string();
  io::write_file_atomically(dir / "result.json", j.dump(2) + "\n");
  if (flags.json)
    print_json(j);
  else if (!flags.quiet)
    fmt::print(
        stderr,
        "\n{}\nwrote {}/report.md (+ report.html, csv, svg, png, json, vtu, LS-DYNA deck {})\n",
        report, dir.string(), deck_path.filename().string());
  return static_cast<int>(kOk);
}

// impact-split: the split of both impacts (rate_split.hpp) into DIR/impact_split.md and
// DIR/result.json. Exit 2 without Prony terms (nothing to split), 1 if a run fails.
int run_impact_split(const ValidateArgs& a, const models::MaterialSet& m,
                     const CommonFlags& flags) {
  if (m.prony_terms <= 0)
    throw io::InputError(a.params, 0, "/prony_terms", io::InputRule::bad_parameter,
                         "impact-split needs Prony terms (prony_terms >= 1): without them the "
                         "impacts have no rate part");
  const fit::RateSplit rs = fit::impact_rate_split(m, {4.0, 6.0, 8.0, 10.0});
  if (!rs.error.empty()) {
    if (flags.json)
      print_json({{"ok", false}, {"error", rs.error}});
    else
      fmt::print(stderr, "calib validate impact-split: {}\n", rs.error);
    return static_cast<int>(kNotConverged);
  }
  const std::filesystem::path dir(a.out == "out/validate/plate-impact" ? "out/validate/impact-split"
                                                                       : a.out);
  const std::string md = "# Impact load split: " + a.params + "\n\n" + fit::rate_split_markdown(rs);
  nlohmann::json j = fit::rate_split_json(rs);
  j["ok"] = true;
  io::write_file_atomically(dir / "impact_split.md", md);
  io::write_file_atomically(dir / "result.json", j.dump(2) + "\n");
  if (flags.json)
    print_json(j);
  else if (!flags.quiet)
    fmt::print(stderr, "{}wrote {}/impact_split.md (+ result.json)\n", md, dir.string());
  return static_cast<int>(kOk);
}

int run_validate(ValidateArgs& a, const CommonFlags& flags) {
  check_options(a);
  models::MaterialSet m = io::read_material_params(a.params);
  if (a.which == "impact-split") return run_impact_split(a, m, flags);
  const bool full = a.which == "full-scale";
  // Section 8, Eq. 6: the coarse mesh's cords carry beta times the fine cord area, E unchanged.
  const fit::CordScaling cs = fit::scale_cords(9.365, 28.572, m.cord_area, m.cord_E);
  if (full) m.cord_area = cs.area_coarse;
  if (full && a.out == "out/validate/plate-impact") a.out = "out/validate/full-scale";
  const specimens::PlateImpactSetup s = setup_from(a, full);
  const std::filesystem::path dir(a.out);
  // A study is section 7.4's runs of the ribbon (full-scale has none: it runs its one case).
  if (!a.study.empty() && !full) {
    nlohmann::json all = nlohmann::json::object();
    for (const char* kind : {"velocity", "friction"})
      if (a.study == "all" || a.study == kind) all[kind] = run_study(kind, m, s, dir, flags);
    all["ok"] = true;
    if (flags.json) print_json(all);
    return static_cast<int>(kOk);
  }
  // The LS-DYNA deck of this run (not of a study's runs), built before anything is simulated.
  const std::filesystem::path deck_path = dir / (full ? "full_scale.k" : "plate_impact.k");
  io::write_file_atomically(deck_path, specimens::lsdyna_plate_impact_deck(m, s));
  if (a.deck_only) {
    if (flags.json)
      print_json({{"ok", true}, {"case", a.which}, {"files", {deck_path.string()}}});
    else if (!flags.quiet)
      fmt::print(stderr, "wrote {}\n", deck_path.string());
    return static_cast<int>(kOk);
  }
  return run_single(a, m, s, cs, dir, deck_path, flags);
}

}  // namespace

Action add_validate(CLI::App& app) {
  auto a = std::make_shared<ValidateArgs>();
  add_validate_options(app, *a);
  return [a](const CommonFlags& flags) { return run_validate(*a, flags); };
}

}  // namespace calib::cli

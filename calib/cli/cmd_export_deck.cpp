// calib export-deck <test> --params FILE: the virtual test as a runnable LS-DYNA keyword deck
// and CalculiX/Abaqus .inp with the calibrated material (decks/decks.hpp), so the test can
// be rerun in the user's own solver; --run-ccx runs the CalculiX deck here and compares its
// curve with calib's own.
#include "calib/cli/command.hpp"
#include "calib/io/atomic_file.hpp"
#include "calib/io/params.hpp"
#include "specimens/curve_text.hpp"
#include "decks/decks.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace calib::cli {

namespace {

struct ExportDeckArgs {
  std::string test, params, cords, out = ".", name, speed_mode = "fast";
  std::vector<std::string> formats{"lsdyna", "calculix"};
  double specimen_angle = 0.0;
  std::optional<double> max_strain;
  int refine = 1;
  bool run_ccx = false;
  int ccx_threads = 2;
};

// Largest |calib - ccx| stress over the ccx points (calib interpolated at the ccx strains),
// as a fraction of calib's peak |stress|: the measure of the CalculiX cross-checks.
struct CurveDiff {
  double max_of_peak = 0.0, at_strain = 0.0, peak = 0.0;
  std::size_t points = 0;
};

CurveDiff compare(const specimens::Curve& calib_curve, const specimens::Curve& ccx) {
  CurveDiff d;
  for (double s : calib_curve.column("stress").values) d.peak = std::max(d.peak, std::abs(s));
  const auto& e = ccx.column("strain").values;
  const auto& s = ccx.column("stress").values;
  const double e_max = calib_curve.column("strain").values.back();
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e[i] > e_max) break;
    const double diff = std::abs(calib_curve.interpolate("strain", "stress", e[i]) - s[i]) / d.peak;
    ++d.points;
    if (diff > d.max_of_peak) d.max_of_peak = diff, d.at_strain = e[i];
  }
  return d;
}

// The options of `calib export-deck` into a; returns --format (its count() tells a given
// --format from the default).
const CLI::Option* add_export_deck_options(CLI::App& app, ExportDeckArgs& a) {
  app.add_option(
         "test", a.test,
         "tension_x | tension_y | compression_prism | compression_cylinder | drop_hammer | gas_gun")
      ->required();
  app.add_option("--params", a.params,
                 "material JSON (params.json of calib fit): A1, A2, nu, cord_E, cord_area, ...")
      ->required();
  app.add_option("--out", a.out, "output directory (default .)");
  app.add_option("--name", a.name, "file stem (default: the test name)");
  const CLI::Option* format = add_format_option(
      app, a.formats, {"lsdyna", "calculix"},
      "lsdyna (<name>.k) and/or calculix (<name>.inp); default both, impacts lsdyna only");
  app.add_option("--cords", a.cords,
                 "cord placement: shared_node (paper) | embedded (CalculiX only) | none");
  app.add_option("--loading", a.speed_mode,
                 "LS-DYNA loading: fast (smooth ramp, what calib runs) | paper (0.5 m/s)")
      ->check(CLI::IsMember({"fast", "paper"}));
  app.add_option("--specimen-angle", a.specimen_angle,
                 "embedded cords: specimen cut at this angle (deg) to the tyre direction");
  app.add_option("--max-strain", a.max_strain,
                 "quasi-static tests: nominal strain at the end of the loading");
  app.add_option("--refine", a.refine, "divide every element size by this factor")
      ->check(CLI::PositiveNumber);
  app.add_flag(
      "--run-ccx", a.run_ccx,
      "run the CalculiX deck with ccx here, write <name>_ccx.csv, compare with calib simulate");
  app.add_option("--ccx-threads", a.ccx_threads, "OMP threads for ccx")->check(CLI::PositiveNumber);
  app.footer(
      "Example:\n  calib export-deck tension_y --params fits/out/table1/params.json --out decks\n"
      "  calib export-deck tension_y --params p.json --format calculix --run-ccx --json\n"
      "  calib export-deck drop_hammer --params p.json --format lsdyna --out decks\n"
      "The plate impact and full-scale decks: calib validate plate-impact|full-scale --params "
      "p.json --deck-only --out decks");
  return format;
}

namespace sp = calib::specimens;
namespace fs = std::filesystem;

// The test's set-up (paper() or fast()) with the options' overrides.
sp::Setup setup_from(const ExportDeckArgs& a, sp::Test t) {
  sp::Setup s = a.speed_mode == "paper" ? sp::Setup::paper(t) : sp::Setup::fast(t);
  if (!a.cords.empty()) s.cords = sp::placement_from_string(a.cords);
  s.specimen_angle_deg = a.specimen_angle;
  if (a.max_strain) {
    if (!(*a.max_strain > 0.0)) throw std::invalid_argument("--max-strain must be positive");
    s.max_strain = *a.max_strain;
  }
  if (a.refine > 1) s = s.refined(a.refine);
  return s;
}

struct DeckFormats {
  bool lsdyna = false, calculix = false;
};

// The decks to write: --format's, where an impact's default drops CalculiX (impacts have LS-DYNA
// decks only) and an asked-for CalculiX impact deck or --run-ccx without one is refused.
DeckFormats deck_formats(const ExportDeckArgs& a, sp::Test t, bool format_given) {
  DeckFormats f;
  f.lsdyna = std::count(a.formats.begin(), a.formats.end(), "lsdyna") > 0;
  f.calculix = std::count(a.formats.begin(), a.formats.end(), "calculix") > 0;
  if (sp::is_impact(t) && f.calculix) {
    if (!format_given && !a.run_ccx)
      f.calculix = false;  // the default: impacts get LS-DYNA only
    else
      throw std::invalid_argument(std::string(sp::to_string(t)) +
                                  " is an impact: CalculiX decks are written for the "
                                  "quasi-static tests only (use --format lsdyna)");
  }
  if (a.run_ccx && !f.calculix) throw std::invalid_argument("--run-ccx needs --format calculix");
  return f;
}

// The CalculiX deck's size for --json.
nlohmann::json deck_summary(const sp::calculix::Deck& deck) {
  std::size_t springs = 0;
  for (const auto& g : deck.springs) springs += g.ends.size();
  return {{"nodes", deck.coordinates.size()},
          {"hexes", deck.hexes.size()},
          {"springs", springs},
          {"spring_groups", deck.springs.size()},
          {"ties", deck.ties.size()},
          {"element", std::string(sp::calculix::to_string(deck.element))}};
}

// --run-ccx: the CalculiX deck run by ccx here, its curve written as <stem>_ccx.csv (appended to
// names) and compared with calib's own. Returns the "ccx" object; code becomes kNotConverged when
// ccx fails.
nlohmann::json run_ccx_check(const ExportDeckArgs& a, const sp::calculix::Deck& deck,
                             const fs::path& deck_file, const models::MaterialSet& m,
                             const sp::Setup& s, const std::string& stem, nlohmann::json& names,
                             const CommonFlags& flags, int& code) {
  const auto exe = sp::calculix::find_ccx();
  if (!exe)
    throw std::invalid_argument("--run-ccx: ccx not found (install calculix-ccx or set CALIB_CCX)");
  if (!flags.quiet && !flags.json)
    fmt::print(stderr, "running ccx on {} ...\n", deck_file.string());
  try {
    const sp::calculix::RunResult r =
        sp::calculix::run(deck, {.ccx = *exe, .threads = a.ccx_threads});
    const sp::Curve ccx_curve = sp::curve_from_calculix(r, m, s);
    const fs::path csv = fs::path(a.out) / (stem + "_ccx.csv");
    io::write_file_atomically(csv, sp::curve_csv(ccx_curve));
    names.push_back(csv.string());
    const sp::Result own = sp::simulate(m, s);
    const CurveDiff d = compare(own.curve, ccx_curve);
    if (!flags.quiet && !flags.json)
      fmt::print(stderr,
                 "ccx: {:.1f} s, {} increments to strain {:.3f}; calib vs ccx: max |d sigma| "
                 "{:.2f} % of peak "
                 "{:.4g} MPa at strain {:.3f}; wrote {}\n",
                 r.wall_seconds, ccx_curve.size() - 1, s.max_strain * r.final_time,
                 100 * d.max_of_peak, d.peak, d.at_strain, csv.string());
    return {{"wall_s", r.wall_seconds},
            {"final_strain", s.max_strain * r.final_time},
            {"increments", ccx_curve.size() - 1},
            {"max_diff_of_peak", d.max_of_peak},
            {"at_strain", d.at_strain},
            {"peak_stress", d.peak},
            {"points", d.points}};
  } catch (const sp::calculix::RunError& e) {
    if (!flags.json) fmt::print(stderr, "ccx failed: {}\n", e.what());
    code = kNotConverged;
    return {{"error", e.what()}};
  }
}

int run_export_deck(const ExportDeckArgs& a, bool format_given, const CommonFlags& flags) {
  if (a.test == "plate-impact" || a.test == "full-scale")
    throw std::invalid_argument(
        "the deck of the " + a.test + " validation case is written by `calib validate " + a.test +
        " --params FILE --deck-only --out DIR`, which takes that run's options");
  const sp::Test t = sp::test_from_string(a.test);
  const models::MaterialSet m = io::read_material_params(a.params);
  const sp::Setup s = setup_from(a, t);
  const std::string stem = a.name.empty() ? std::string(sp::to_string(t)) : a.name;
  if (stem.find('/') != std::string::npos)
    throw std::invalid_argument("--name must be a file stem without '/'");
  const DeckFormats want = deck_formats(a, t, format_given);

  // Build every text before writing any file: a rejected set-up leaves nothing behind.
  std::vector<std::pair<fs::path, std::string>> files;
  std::optional<sp::calculix::Deck> deck;
  if (want.lsdyna)
    files.emplace_back(fs::path(a.out) / (stem + ".k"), sp::lsdyna_specimen_deck(m, s));
  if (want.calculix) {
    deck = sp::calculix_specimen_deck(m, s);
    files.emplace_back(fs::path(a.out) / (stem + ".inp"), sp::calculix::deck_text(*deck));
  }
  nlohmann::json j{{"ok", true}, {"test", sp::to_string(t)}, {"cords", sp::to_string(s.cords)}};
  nlohmann::json names = nlohmann::json::array();
  for (const auto& [path, text] : files) {
    io::write_file_atomically(path, text);
    names.push_back(path.string());
  }
  if (deck) j["calculix"] = deck_summary(*deck);
  if (!flags.quiet && !flags.json)
    for (const auto& f : names) fmt::print(stderr, "wrote {}\n", f.get<std::string>());

  int code = kOk;
  if (a.run_ccx)
    j["ccx"] = run_ccx_check(a, *deck, files.back().first, m, s, stem, names, flags, code);
  j["files"] = names;
  j["ok"] = code == kOk;
  if (flags.json) print_json(j);
  return code;
}

}  // namespace

Action add_export_deck(CLI::App& app) {
  auto a = std::make_shared<ExportDeckArgs>();
  const CLI::Option* format = add_export_deck_options(app, *a);
  return [a, format](const CommonFlags& flags) {
    return run_export_deck(*a, format->count() > 0, flags);
  };
}

}  // namespace calib::cli

// calib make-synthetic --out DIR: the synthetic "laboratory" set experiments/tyre_synthetic —
// the five virtual tests of [KM07] §4-5 run with Table 1 and seeded 2 % multiplicative Gaussian
// noise on the measured column, each CSV with a metadata JSON that says it is synthetic and how
// it was made. For testing the calibration (recover Table 1 from them); never measured data.
// --rate: the rate-dependent set experiments/tyre_synthetic_rate (synthetic/synthetic.hpp
// rate_tests: Table 1 as instantaneous split-law constants plus two Prony terms, tension_y and
// the prism at two laboratory speeds).
#include "calib/cli/command.hpp"
#include "calib/io/atomic_file.hpp"
#include "specimens/curve_text.hpp"
#include "specimens/specimen.hpp"
#include "synthetic/synthetic.hpp"
#include "models/rubber_law.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <string>

namespace calib::cli {

namespace {
struct SyntheticArgs {
  std::string
      out;  // empty: experiments/tyre_synthetic, with --rate experiments/tyre_synthetic_rate
  unsigned seed = 20070201;
  double noise = 0.02;
  int points = specimens::kSyntheticPoints;
  std::string cords = "shared_node";
  std::vector<double>
      angle_tests;    // extra tension_x specimens cut at these angles (embedded cords)
  bool rate = false;  // the rate-dependent set (synthetic/synthetic.hpp rate_tests)
};

// The options of `calib make-synthetic` into a.
void add_make_synthetic_options(CLI::App& app, SyntheticArgs& a) {
  app.add_option("--out", a.out,
                 "output directory (default experiments/tyre_synthetic; with --rate "
                 "experiments/tyre_synthetic_rate)");
  app.add_option("--seed", a.seed, "noise seed (test i uses seed + i)")->capture_default_str();
  app.add_option("--noise", a.noise, "relative standard deviation of the multiplicative noise")
      ->capture_default_str();
  app.add_option("--points", a.points, "points per curve")
      ->check(CLI::Range(3, 10000))
      ->capture_default_str();
  app.add_option(
         "--cords", a.cords,
         "cord placement of every test: shared_node (paper, angle set by the mesh) | embedded")
      ->check(CLI::IsMember({"shared_node", "embedded"}))
      ->capture_default_str();
  app.add_option(
      "--angle-test", a.angle_tests,
      "also a tension_x specimen cut at this angle (deg) from the tyre direction, written as "
      "tension_x_at_<deg>.csv (needs --cords embedded; repeatable)");
  app.add_flag("--rate", a.rate,
               "the rate-dependent set: Table 1 as the instantaneous split-law constants plus two "
               "Prony terms; tension_y and the compression prism at 0.1 and 10 mm/s laboratory "
               "speed (<test>_slow.csv, <test>_fast.csv), tension_x at 0.1 mm/s, the impacts");
  app.footer(
      "Example:\n  calib make-synthetic --out experiments/tyre_synthetic\n"
      "  calib make-synthetic --rate --out experiments/tyre_synthetic_rate\n"
      "  calib make-synthetic --cords embedded --angle-test 45 --out "
      "experiments/tyre_synthetic_embedded");
}

// The command line that remakes the set, recorded in every metadata file.
std::string generating_command(const SyntheticArgs& a, specimens::CordPlacement cords) {
  std::string command =
      fmt::format("calib make-synthetic --out {} --seed {} --noise {} --points {}", a.out, a.seed,
                  a.noise, a.points);
  if (cords != specimens::CordPlacement::shared_node) command += " --cords " + a.cords;
  for (double ang : a.angle_tests) command += fmt::format(" --angle-test {}", ang);
  if (a.rate) command += " --rate";
  return command;
}

// One CSV's metadata: what it is (synthetic, never measured), how it was made (set-up, material,
// noise, seed, command) and the run's statistics without its timings.
nlohmann::json synthetic_metadata(const specimens::Result& r, const specimens::Setup& s,
                                  specimens::Test t, const models::MaterialSet& m,
                                  const std::vector<std::string>& cols, const std::string& y,
                                  const std::string& command, unsigned seed, double noise,
                                  const std::string& material_text) {
  using namespace calib::specimens;
  nlohmann::json meta{
      {"columns", curve_columns_json(r.curve, cols)},
      {"specimen", setup_json(s)},
      {"mode",
       is_impact(t) ? "impact" : (is_tension(t) ? "uniaxial_tension" : "uniaxial_compression")},
      {"synthetic", true},
      {"measured", false},
      {"provenance", "SYNTHETIC: simulated by calib's explicit virtual laboratory with " +
                         material_text +
                         " and seeded "
                         "multiplicative Gaussian noise on '" +
                         y + "'; not a measurement"},
      {"generated_by", command},
      {"seed", seed},
      {"noise",
       {{"kind", "multiplicative_gaussian"},
        {"relative_sigma", noise},
        {"column", y},
        {"rng", "std::mt19937 + Box-Muller (specimens/synthetic.hpp)"}}},
      {"parameters",
       {{"A1", m.A1},
        {"A2", m.A2},
        {"nu", m.nu},
        {"cord_E", m.cord_E},
        {"cord_area", m.cord_area},
        {"cord_angle_deg", m.cord_angle_deg},
        {"rho0_kg_per_m3", m.rho0 * 1e6},
        {"form", models::to_string(m.form)}}},
      {"run", stats_json(r.stats)}};
  put_prony_parameters(meta["parameters"], m);
  meta["run"].erase("wall_seconds");  // keeps regenerated files byte-identical
  meta["run"].erase("build_seconds");
  return meta;
}

int run_make_synthetic(SyntheticArgs a, const CommonFlags& flags) {
  using namespace calib::specimens;
  if (a.out.empty())
    a.out = a.rate ? "experiments/tyre_synthetic_rate" : "experiments/tyre_synthetic";
  const models::MaterialSet m = a.rate ? table1_rate_material() : table1_material();
  const std::string material_text =
      a.rate ? "[KM07] Table 1 as instantaneous split-law constants with two Prony terms"
             : "[KM07] Table 1";
  const CordPlacement cords = placement_from_string(a.cords);
  if (!a.angle_tests.empty() && cords != CordPlacement::embedded) {
    fmt::print(stderr,
               "calib make-synthetic: --angle-test needs --cords embedded (shared-node cords "
               "follow the mesh)\n");
    return static_cast<int>(kBadInput);
  }
  const std::string command = generating_command(a, cords);
  struct Item {
    Test test;
    double specimen_angle;
    double test_speed_mm_per_s = 0.0;
    std::string stem;        // empty: the test's name (and the angle)
    double run_speed = 0.0;  // mm/ms; 0: Setup::fast's
  };
  std::vector<Item> items;
  if (a.rate)
    for (const RateTest& rt : rate_tests())
      items.push_back({rt.test, 0.0, rt.test_speed_mm_per_s, rt.stem, rt.run_speed});
  else
    for (Test t : synthetic_tests()) items.push_back({t, 0.0});
  for (double ang : a.angle_tests) items.push_back({Test::tension_x, ang});
  nlohmann::json summary{
      {"ok", true}, {"out", a.out}, {"generated_by", command}, {"files", nlohmann::json::array()}};
  unsigned index = 0;
  for (const Item& item : items) {
    const Test t = item.test;
    Setup s = Setup::fast(t);
    s.output_points = a.points;
    s.cords = cords;
    s.specimen_angle_deg = item.specimen_angle;
    s.test_speed = item.test_speed_mm_per_s * 1e-3;  // mm/s -> mm/ms
    if (item.run_speed > 0.0) s.speed = item.run_speed;
    const std::string stem = !item.stem.empty() ? item.stem
                             : item.specimen_angle != 0.0
                                 ? fmt::format("{}_at_{}", to_string(t), item.specimen_angle)
                                 : std::string(to_string(t));
    if (!flags.quiet && !flags.json) fmt::print(stderr, "make-synthetic: {} ...\n", stem);
    Result r = simulate(m, s);
    const unsigned seed = a.seed + index++;
    const std::string y = measured_column(t);
    add_multiplicative_noise(r.curve, y, a.noise, seed);
    const std::vector<std::string> cols = synthetic_columns(t);
    const std::filesystem::path csv = std::filesystem::path(a.out) / (stem + ".csv");
    io::write_file_atomically(csv, curve_csv(r.curve, cols));
    const nlohmann::json meta =
        synthetic_metadata(r, s, t, m, cols, y, command, seed, a.noise, material_text);
    io::write_file_atomically(csv.string() + ".json", meta.dump(2) + "\n");
    summary["files"].push_back(csv.string());
    if (!flags.quiet && !flags.json)
      fmt::print(stderr, "  wrote {} ({} points, {} steps, {:.1f} s)\n", csv.string(),
                 r.curve.size(), r.stats.steps, r.stats.wall_seconds);
  }
  if (flags.json) print_json(summary);
  return static_cast<int>(kOk);
}

}  // namespace

Action add_make_synthetic(CLI::App& app) {
  auto a = std::make_shared<SyntheticArgs>();
  add_make_synthetic_options(app, *a);
  return [a](const CommonFlags& flags) { return run_make_synthetic(*a, flags); };
}

}  // namespace calib::cli

// calib export: the calibrated material as LS-DYNA keyword, Abaqus/CalculiX and OpenRadioss cards.
#include "calib/cli/command.hpp"
#include "calib/fit/report.hpp"
#include "calib/io/atomic_file.hpp"
#include "calib/io/cards.hpp"
#include "calib/io/error.hpp"
#include "calib/io/params.hpp"
#include "models/rubber_law.hpp"
#include "models/units.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace calib::cli {
namespace {

struct ExportArgs {
  std::string params;  // calib/io/params.hpp: A1, A2, nu, cord_E, cord_area, cord_angle_deg, rho0
  std::optional<double> a1, a2, nu, cord_e, cord_area, cord_length;
  std::optional<double>
      rho0_kg_m3;  // default: the params file's rho0, else 1020 kg/m^3 ([KM07] section 3)
  // r = V_fibres / V_rubber and the mean cable length L0 of the user's mesh; default: those of
  // the tension_x specimen with this material (calib::fit::card_cords, as `calib fit` writes).
  std::optional<double> volume_fraction;
  bool no_cords = false, plate = false;
  io::CardIds ids;
  std::string out = ".";
  std::string name = "tyre";
  std::vector<std::string> formats{"lsdyna", "abaqus", "openradioss"};
};

// The material: the params file (if any) with the flags' overrides.
models::MaterialSet material_from(const ExportArgs& a) {
  models::MaterialSet m;
  // A1/A2 may come from the flags instead of the file; then the file need not have them.
  if (!a.params.empty()) m = io::read_material_params(a.params, !(a.a1 && a.a2));
  if (a.a1) m.A1 = *a.a1;
  if (a.a2) m.A2 = *a.a2;
  if (a.nu) m.nu = *a.nu;
  if (a.cord_e) m.cord_E = *a.cord_e;
  if (a.cord_area) m.cord_area = *a.cord_area;
  return m;
}

// Options and material checked before any card is built (exit 2, nothing written).
void check_options(const ExportArgs& a, const models::MaterialSet& m) {
  if (!(m.nu > -1.0 && m.nu < 0.5))
    throw std::invalid_argument(fmt::format("--nu {} must lie in (-1, 0.5)", m.nu));
  // The law's own small-strain shear modulus: 2 (A1 + A2) for Mooney-Rivlin, 2 C10 for Yeoh.
  if (const double mu0 = models::rubber_shear_modulus(m); !(mu0 > 0.0))
    throw std::invalid_argument(fmt::format(
        "the {} rubber's small-strain shear modulus {} must be > 0 (Mooney-Rivlin: 2 (A1 + A2), "
        "Yeoh: 2 C10)",
        models::to_string(m.form), mu0));
  if (a.volume_fraction && !(*a.volume_fraction >= 0.0))
    throw std::invalid_argument("--volume-fraction must be >= 0");
  if (a.cord_length && !(*a.cord_length > 0.0))
    throw std::invalid_argument("--cord-length must be positive");
  if (a.rho0_kg_m3 && !(*a.rho0_kg_m3 > 0.0))
    throw std::invalid_argument("--rho0 must be positive");
  if (a.name.empty() || a.name.find('/') != std::string::npos)
    throw std::invalid_argument("--name must be a non-empty file stem without '/'");
  // LS-DYNA material ids share one namespace: the parts' *PART cards point at them.
  if (a.ids.rubber_mid == a.ids.cord_mid && !a.no_cords)
    throw std::invalid_argument(fmt::format(
        "--rubber-id and --cord-id are both {}: material ids must differ", a.ids.rubber_mid));
  if (a.plate &&
      (a.ids.plate_mid == a.ids.rubber_mid || (!a.no_cords && a.ids.plate_mid == a.ids.cord_mid)))
    throw std::invalid_argument(fmt::format(
        "--plate-id {} is also the rubber's or the cords' material id", a.ids.plate_mid));
}

// The card set of material m with the flags' mesh data, parts and ids.
io::CardSet card_set(const ExportArgs& a, const models::MaterialSet& m) {
  // Both parts get the reduced density rho0/(1+r) ([KM07] section 3, docs/theory.md 3.5): r and
  // L0 from the flags (the user's mesh) or, as `calib fit` writes them, of the tension_x
  // specimen with this material (calib/fit/report.hpp card_cords: why that one).
  io::CardSet s = fit::tyre_cards(m, a.name);
  if (a.volume_fraction) {
    s.volume_fraction = *a.volume_fraction;
    s.volume_fraction_source = "your mesh (--volume-fraction)";
    s.rubber_density = s.cord_density = m.reduced_density(*a.volume_fraction);
  }
  if (a.cord_length) {
    s.cord_element_length = *a.cord_length;
    s.cord_length_source = "your mesh (--cord-length)";
  }
  s.cords = !a.no_cords;
  if (a.plate) s.plate = models::paper_plate_material();
  s.ids = a.ids;
  return s;
}

// The --json object: the files, the constants and densities written, the ids.
nlohmann::json export_json(const nlohmann::json& names, const models::MaterialSet& m,
                           const io::CardSet& s) {
  nlohmann::json j{{"files", names},
                   {"units", units::kSystemName},
                   {"A1", m.A1},
                   {"A2", m.A2},
                   {"nu", m.nu},
                   {"rubber_density", s.rubber_density},
                   {"cords", s.cords},
                   {"cord_E", s.tyre.cord_E},
                   {"cord_area", m.cord_area},
                   {"volume_fraction", *s.volume_fraction},
                   {"volume_fraction_source", s.volume_fraction_source},
                   {"ids",
                    {{"rubber", s.ids.rubber_mid},
                     {"cord", s.ids.cord_mid},
                     {"plate", s.ids.plate_mid},
                     {"radioss_unit", s.ids.radioss_unit}}}};
  if (s.cords && s.cord_element_length) {
    j["cord_element_length"] = *s.cord_element_length;
    j["cord_vol"] = *s.cord_element_length * m.cord_area;
  }
  return j;
}

int run(const ExportArgs& a, const CommonFlags& flags) {
  models::MaterialSet m = material_from(a);
  check_options(a, m);
  if (a.rho0_kg_m3) m.rho0 = *a.rho0_kg_m3 * units::kg_per_m3;
  const io::CardSet s = card_set(a, m);

  namespace fs = std::filesystem;
  // Build every text before writing any, so a validation error leaves no file behind.
  std::vector<std::pair<fs::path, std::string>> files;
  for (const auto& f : a.formats) {
    if (f == "lsdyna")
      files.emplace_back(fs::path(a.out) / (a.name + ".k"), io::lsdyna_keyword(s));
    else if (f == "abaqus")
      files.emplace_back(fs::path(a.out) / (a.name + "_abaqus.inp"), io::abaqus_inp(s));
    else if (f == "openradioss")
      files.emplace_back(fs::path(a.out) / (a.name + "_openradioss.inc"), io::radioss_inc(s));
  }
  nlohmann::json names = nlohmann::json::array();
  for (const auto& [path, text] : files) {
    io::write_file_atomically(path, text);
    names.push_back(path.string());
  }
  if (flags.json) {
    print_json(export_json(names, m, s));
  } else if (!flags.quiet) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n.get<std::string>();
    fmt::print("export: {} ({}; rubber density {:.6g} g/mm^3 = rho0/(1+{:.4f}), r of {})\n", list,
               units::kSystemName, s.rubber_density, *s.volume_fraction, s.volume_fraction_source);
  }
  return kOk;
}

}  // namespace

Action add_export(CLI::App& app) {
  auto a = std::make_shared<ExportArgs>();
  app.add_option("--params", a->params,
                 "params JSON (fit-curve --out or fit's params.json); flags override it")
      ->check(CLI::ExistingFile);
  app.add_option("--A1", a->a1, "Mooney-Rivlin A1 = C10 (MPa)");
  app.add_option("--A2", a->a2, "Mooney-Rivlin A2 = C01 (MPa)");
  app.add_option("--nu", a->nu, "rubber Poisson ratio (default 0.495)");
  app.add_option("--cord-E", a->cord_e, "cord Young's modulus (MPa, default 250)");
  app.add_option("--cord-area", a->cord_area, "cord cross-section (mm^2, default 3)");
  app.add_option("--cord-length", a->cord_length,
                 "mean cable length L0 of your mesh (mm): SECTION_BEAM VOL = CA L0 (default: the "
                 "mean of the tension_x specimen, 7.171)");
  app.add_option("--rho0", a->rho0_kg_m3, "actual tyre density (kg/m^3, default 1020)");
  app.add_option("--volume-fraction", a->volume_fraction,
                 "r = V_fibres/V_rubber of your mesh; densities rho0/(1+r) (default: of the "
                 "tension_x specimen, 0.568 at CA 3 mm^2)");
  app.add_option("--rubber-id", a->ids.rubber_mid,
                 "rubber material id: LS-DYNA MID and OpenRadioss mat_ID (default 1)")
      ->check(CLI::Range(1, 99999999));
  app.add_option("--cord-id", a->ids.cord_mid, "cord material id, LS-DYNA MID (default 2)")
      ->check(CLI::Range(1, 99999999));
  app.add_option("--plate-id", a->ids.plate_mid, "plate material id, LS-DYNA MID (default 3)")
      ->check(CLI::Range(1, 99999999));
  app.add_option("--unit-id", a->ids.radioss_unit,
                 "OpenRadioss /UNIT id of the g-mm-ms unit block (default 1; 0: no /UNIT, the "
                 "deck's /BEGIN input units must be g mm ms)")
      ->check(CLI::Range(0, 99999999));
  app.add_flag("--no-cords", a->no_cords, "rubber only");
  app.add_flag("--plate", a->plate, "also the 2024 aluminium plate, MAT_024 with [KM07] Table 2");
  app.add_option("--out", a->out, "output folder (default .)");
  app.add_option("--name", a->name, "file stem (default tyre)");
  add_format_option(app, a->formats, {"lsdyna", "abaqus", "openradioss"},
                    "lsdyna (<name>.k), abaqus (<name>_abaqus.inp), openradioss "
                    "(<name>_openradioss.inc, /MAT/LAW42); "
                    "default all three");
  app.footer(
      "Example:\n  calib export --A1 0.5 --A2 4.2 --plate --out fits/out/table1\n"
      "  calib export --params fits/out/table1/params.json --format openradioss --out out/radioss "
      "--json");
  return [a](const CommonFlags& f) { return run(*a, f); };
}

}  // namespace calib::cli

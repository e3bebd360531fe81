// Curves from test machines (Zwick testXpert, Instron Bluehill, ... exports) turned into the
// nominal (engineering) stress-strain that calib fits: force-displacement through the specimen
// geometry, true (log) strain and true (Cauchy) stress through incompressibility.
//
// Columns (csv.hpp reads them; the first one present, in this order, is used):
//   abscissa  stretch | nominal strain | true strain | displacement
//   ordinate  nominal stress | true stress | force
// so a file that has both a machine's force/travel and its computed nominal stress/strain is
// read from the nominal columns, untouched.
//
// Conversions (uniaxial test, gauge length L0 [mm], initial cross-section A0 [mm^2]):
//   e      = d / L0                    displacement d -> nominal strain
//   e      = exp(eps) - 1              true (log, Hencky) strain eps -> nominal strain
//                                      (lambda = L/L0 = exp(eps) by definition of eps)
//   P      = F / A0                    force F [N] -> nominal stress [MPa = N/mm^2]
//   P      = sigma / lambda            true stress sigma -> nominal stress. Under
//                                      incompressibility the current area of a uniaxial
//                                      specimen is A = A0 / lambda (A L = A0 L0), so
//                                      sigma = F / A = lambda F / A0 = lambda P. This holds for
//                                      uniaxial tension and compression only: calib refuses
//                                      it for any other mode (docs/theory.md 1.4).
// Geometry comes from the metadata JSON beside the CSV (csv.hpp: <file>.json or
// <stem>.meta.json),
//     {"specimen": {"gauge_length_mm": 75, "area_mm2": 200}}
// where "area_mm2" may instead be "width_mm" and "thickness_mm" (A0 = w t; giving all three
// requires them to agree), or from NominalSpec (the CLI's --gauge-length and --area), which
// wins over the JSON. The mode is NominalSpec::mode, else the JSON's "mode", else uniaxial;
// "uniaxial", "uniaxial_tension" and "uniaxial_compression" are uniaxial.
//
// Every conversion done is recorded in Curve::meta["conversion"], an array of objects
//   {"column": "force [N]", "from": "force", "to": "nominal stress", "rule": "P = F / A0",
//    "A0_mm2": 200, "source": "x.csv.json /specimen/area_mm2"}
// and the curve's x_quantity / y_quantity become "strain" / "stress".
//
// Errors are InputError naming the file (the CSV, or the JSON where a JSON value is at fault),
// the line or the JSON key, and the rule: a force column without an area, an area or gauge
// length <= 0 or not a number, true stress in a mode that is not uniaxial, a stretch <= 0.
//
// Example
//   calib::io::Curve c = calib::io::read_nominal_curve("lab/zwick_run3.csv");   // meta beside it
//   calib::io::Curve d = calib::io::read_nominal_curve("lab/fd.csv", {.gauge_length_mm = 75,
//   .area_mm2 = 200});
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "calib/io/csv.hpp"

namespace calib::io {

struct NominalSpec {
  std::optional<double> gauge_length_mm;  // overrides /specimen/gauge_length_mm
  std::optional<double> area_mm2;   // overrides /specimen/area_mm2 (or width_mm * thickness_mm)
  std::optional<std::string> mode;  // overrides /mode
  // How the overrides are called in messages (the CLI's option names).
  std::string gauge_length_name = "--gauge-length", area_name = "--area", mode_name = "--mode";
  std::size_t min_points = 3;
  bool require_increasing_x = true;
};

// The columns read_nominal_curve asks csv.hpp for (see the header comment).
CurveSpec nominal_columns(const NominalSpec& spec = {});

// True for the modes in which P = sigma / lambda holds: uniaxial, uniaxial_tension,
// uniaxial_compression.
bool is_uniaxial_mode(std::string_view mode);

// Converts a curve read with nominal_columns() to nominal strain (or stretch) and nominal
// stress. A curve that is already nominal comes back unchanged (no "conversion" entry).
Curve to_nominal(Curve raw, const NominalSpec& spec = {});

// read_curve(file, nominal_columns(spec)) followed by to_nominal(). Throws InputError.
Curve read_nominal_curve(const std::filesystem::path& file, const NominalSpec& spec = {});

}  // namespace calib::io

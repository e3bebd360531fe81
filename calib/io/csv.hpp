// Reading measured curves (CSV with units) into calib's internal units (models/units.hpp:
// mm-ms-g-N-MPa-mJ; strain as a fraction).
//
// Accepted files
//   - a header row of column names, then one row per point; '#' lines are comments, blank
//     lines are skipped; separator ',' or ';' or whitespace, detected from the header row
//     (';' if present, else ',' if present, else whitespace);
//   - a unit per column, in the header:  "stress [MPa]", "stress (MPa)", "nominal_stress_MPa",
//     "strain [%]"; or in a units row right under the header whose every cell is a unit in
//     brackets, as test machines export it: "(s),(mm),(N)"; or in a metadata JSON beside the
//     file, <file>.json ("x.csv.json") or <stem>.meta.json ("x.meta.json"):
//       { "columns": { "strain": {"quantity": "strain", "unit": "%"},
//                      "stress": {"quantity": "stress", "unit": "kPa"} },
//         "mode": "uniaxial", "specimen": {...}, "provenance": "..." }
//     The JSON may name a column's quantity and/or unit; if the header also gives a unit they
//     must agree. A key "#<n>" names the n-th column (1-based) whatever its header says.
//     Everything in the JSON is handed back in Curve::meta.
//   - column names in UTF-8. The Chinese names of test-machine exports are recognised in UTF-8
//     and in GBK (code page 936): 时间 time, 位移 / 变形 displacement, 力 / 试验力 / 负荷 / 载荷
//     force, 应力 stress, 应变 strain (experiments/vhb4910); a header cell in any other
//     encoding is shown with its bytes escaped ("\xB2\xE2") and can be named by "#<n>".
//   - cells may be quoted ("0.0200"); line ends LF or CRLF; a UTF-8 byte-order mark is skipped.
//   - quantities (inferred from the column name, or "quantity" in the JSON) and units:
//       stretch        -, 1, (none)
//       strain         nominal (engineering): -, 1, mm/mm, fraction, (none) -> fraction; %
//       stress         nominal: MPa, N/mm2, kPa, Pa, GPa, psi, ksi, kgf/cm2 (= kg/cm2)
//       true_strain, true_stress   recognised so that they are never mistaken for the nominal
//                      ones (names containing true/log/hencky/cauchy); ask for them by quantity
//       force          N, kN
//       displacement   mm, m
//       time           ms, s, us
//     A dimensional quantity without a unit is an error (missing_unit): we do not guess MPa.
//   - only the two requested columns must be numeric and have known units; other columns
//     (a "note" column, a temperature) are carried past, but every row must have as many
//     cells as the header and header names must be unique.
//   - limits: no quoted separators inside cells; in whitespace-separated files a column name
//     cannot contain blanks (write nominal_stress, not "nominal stress"), units in [..] or (..)
//     may follow the name after a blank.
//
// Example
//   calib::io::Curve c = calib::io::read_curve("experiments/treloar/uniaxial.csv",
//                                              {.x = {"stretch", "strain"}, .y = {"stress"}});
//   std::vector<double> lambda = c.stretch();   // works for stretch or nominal strain columns
//
// Every problem raises InputError (error.hpp) naming file, line and column.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/io/error.hpp"

namespace calib::io {

struct Curve {
  std::string path;                    // as given to the reader (used in error messages)
  std::string x_name, y_name;          // column names without unit decoration
  std::string x_quantity, y_quantity;  // "stretch", "strain", "stress", "force", ...
  std::vector<double> x, y;            // internal units (strain as fraction, stress MPa, ...)
  nlohmann::json meta;                 // the metadata JSON (object), or an empty object
  // Where the data came from, for messages about a point or a column after reading
  // (nominal.hpp's conversions): 1-based header line and column numbers, the units as written,
  // the metadata file ("" if none) and the source line of every point.
  std::size_t header_line = 0, x_column = 0, y_column = 0;
  std::string x_unit, y_unit;
  std::string meta_path;
  std::vector<std::size_t> lines;

  // Stretch lambda from the abscissa: x itself for a stretch column, 1 + x for nominal strain,
  // exp(x) for true strain. Any other quantity raises InputError(wrong_quantity).
  std::vector<double> stretch() const;
};

// lambda = 1 + e for nominal (engineering) strain e.
inline double stretch_from_strain(double nominal_strain) { return 1.0 + nominal_strain; }

// Which columns to read. Each list is tried in order; an entry matches a column whose name
// equals it (the raw header text or the name without its unit, case-insensitive), or, failing
// any name match, whose quantity equals it (then it must be the only such column).
struct CurveSpec {
  std::vector<std::string> x{"stretch", "strain"};
  std::vector<std::string> y{"stress"};
  std::size_t min_points = 3;
  bool require_increasing_x = true;  // strictly increasing abscissa (interpolation needs it)
};

// One column as understood from header + metadata (exposed for the CLI's `inspect`).
struct ColumnInfo {
  std::string header;    // raw header cell
  std::string name;      // without unit decoration
  std::string quantity;  // "" if not recognised
  std::string unit;      // as written ("" if none)
  double factor = 1.0;   // value_internal = value_file * factor
};

// Reads `file` (and its metadata JSON if present). Throws InputError.
Curve read_curve(const std::filesystem::path& file, const CurveSpec& spec = {});

// Same on text already in memory: `display_path` is used in messages; `meta` is the parsed
// metadata (or nullopt). Used by tests and by callers that got the CSV from elsewhere.
Curve parse_curve(std::string_view text, const std::string& display_path,
                  const CurveSpec& spec = {},
                  const std::optional<nlohmann::json>& meta = std::nullopt,
                  const std::string& meta_path = "");

// The metadata file that belongs to `csv` (<file>.json or <stem>.meta.json), if any. Both
// present is an error (bad_metadata): we will not silently pick one.
std::optional<std::filesystem::path> find_metadata(const std::filesystem::path& csv);

// Reads and parses a metadata JSON; parse errors become InputError with line and char.
nlohmann::json read_metadata(const std::filesystem::path& file);

// Any JSON file (parameter files, ...): unreadable -> InputError(unreadable); a syntax error ->
// InputError(bad_metadata) at "<file>:<line>: char <n>: <what>: <parser message>".
nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what);
nlohmann::json parse_json_text(const std::string& text, const std::string& display_path,
                               const std::string& what);

// Conversion factor to internal units for `unit` of `quantity`, or nullopt if unknown.
std::optional<double> unit_factor(std::string_view quantity, std::string_view unit);

// Quantity guessed from a column name ("nominal_stress" -> "stress"), "" if none.
std::string infer_quantity(std::string_view column_name);

}  // namespace calib::io

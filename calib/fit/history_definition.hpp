// Definition of a material-point history fit (history_fit.hpp): the JSON that `calib fit-curve
// --definition` runs (fits/vhb4910.json, fits/README.md).
//
// Schema (every object rejects unknown keys; paths are relative to the definition's folder):
//   {
//     "name": "vhb4910",                   required; output folder out/<name>/ by default
//     "description": "...",
//     "output_dir": "out/vhb4910",         optional, relative to the definition's folder
//     "material": {"form": "yeoh", "prony_terms": 4},       as in calib fit (definition.hpp)
//     "parameters": {"C10": {"value": 0.03, "free": true, "lower": 1e-3, "scale": 0.01}, ...},
//                                          rows of the parameter table (parameters.hpp); tau
//                                          rows are fitted in ln(tau) (history_fit.hpp)
//     "specimen": {"gauge_length_mm": 80, "area_mm2": 22},  geometry of every curve (else
//                                          each CSV's metadata JSON, calib/io/nominal.hpp)
//     "force_offset": "first_row" | "none", the load-cell offset: "first_row" subtracts the
//                                          first row's stress (the unloaded specimen at
//                                          displacement 0) from every row; default first_row
//     "normalize": true,                   residuals / the curve's max |P| (default true)
//     "slack_below": 0.01,                 loading_unloading: the unloading points from the
//                                          first one whose measured stress is below this
//                                          fraction of the curve's peak on are not fitted (the
//                                          film is slack there, not in uniaxial tension); they
//                                          are predicted and reported. Default 0: fit all
//     "sampling": {"points": 200, "ramp_points": 40, "hold_points": 120},   see sample_rows
//     "curves": [{"csv": "...", "kind": "loading_unloading" | "relaxation",
//                 "group": "0.01 /s",      plot group (default: the kind)
//                 "weight": 1.0}],
//     "optimizer": {"max_iterations": 200, "function_tolerance": 1e-10,
//                   "gradient_tolerance": 1e-10, "parameter_tolerance": 1e-10,
//                   "substeps": 1, "threads": 1}
//   }
// A CSV that does not parse is an io::InputError (file, line, column, rule); a schema error is
// std::invalid_argument naming the key; both before any fitting (exit code 2).
#pragma once

#include "calib/fit/history_fit.hpp"
#include "calib/fit/parameters.hpp"
#include "calib/io/history.hpp"
#include "models/material_set.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace calib::fit {

struct HistorySampling {
  std::size_t points = 200;       // loading_unloading: points uniform in time
  std::size_t ramp_points = 40;   // relaxation: points uniform in time over the ramp
  std::size_t hold_points = 120;  // relaxation: points log-uniform in the time since the peak
};

// Where each fitted curve came from.
struct HistorySource {
  std::string csv;             // as written in the definition
  std::filesystem::path path;  // resolved
  std::size_t rows = 0;        // rows in the file
  double offset_MPa = 0.0;     // the subtracted load-cell offset (nominal stress)
  double peak_stretch = 0.0;   // measured
  double peak_time_ms = 0.0;   // time of the peak stretch
  nlohmann::json conversion;   // nominal.hpp's records
};

struct HistoryDefinition {
  std::string name, description;
  std::filesystem::path file, base_dir, output_dir;
  models::MaterialSet material;
  ParameterTable parameters;
  HistoryFitOptions optimizer;
  HistorySampling sampling;
  std::string force_offset = "first_row";
  bool normalize = true;
  double slack_below = 0.0;                      // fraction of a cycle's peak stress (header)
  double gauge_length_mm = 0.0, area_mm2 = 0.0;  // 0: from each CSV's metadata
  std::vector<HistoryCurve> curves;
  std::vector<HistorySource> sources;  // one per curve
  nlohmann::json source;               // as read
};

// The rows of a history that the fit uses, ascending, always with the first and last row and
// the row of the largest stretch (the turning point of a cycle, the end of a ramp):
//   loading_unloading  `points` rows nearest to equally spaced times over the record;
//   relaxation         `ramp_points` equally spaced in time up to the peak, then `hold_points`
//                      log-spaced in the time since the peak (dense where the stress relaxes
//                      fastest, sparse over the long tail).
std::vector<std::size_t> sample_rows(const io::StretchHistory& h, const std::string& kind,
                                     const HistorySampling& s);

// Parses the schema, reads and samples every CSV. base_dir resolves paths.
HistoryDefinition parse_history_definition(const nlohmann::json& j,
                                           const std::filesystem::path& base_dir);
// Reads the file (InputError if unreadable / not JSON) and parses it.
HistoryDefinition load_history_definition(const std::filesystem::path& file);

}  // namespace calib::fit

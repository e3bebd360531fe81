// A measured test history: time, stretch and nominal stress at every row of a test-machine
// export, for fits that drive a material point with the measured history (a loading-unloading
// cycle, a relaxation) rather than a monotonic curve (calib/fit/history_fit.hpp).
//
// The file is read by csv.hpp twice on the same rows: a time column (quantity "time") and the
// stretch-stress pair of nominal.hpp (stretch | nominal strain | true strain | displacement;
// nominal stress | true stress | force), converted to stretch and nominal stress with the
// specimen geometry of NominalSpec or the metadata JSON (lambda = 1 + d / L0, P = F / A0). The
// abscissa need not increase (the unloading branch comes back); time must increase strictly.
//
// Example
//   calib::io::NominalSpec g{.gauge_length_mm = 80, .area_mm2 = 22};
//   auto h = calib::io::read_stretch_history(
//       "experiments/vhb4910/uniaxial_loading_unloading/0d01_1d5.csv", g);
//   // h.time_ms, h.stretch, h.stress (MPa), h.lines (source line of every row)
#pragma once

#include "calib/io/nominal.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace calib::io {

struct StretchHistory {
  std::string path;                // as given (messages)
  std::vector<double> time_ms;     // internal time unit (ms), strictly increasing
  std::vector<double> stretch;     // loading-direction stretch, > 0
  std::vector<double> stress;      // nominal stress, MPa
  std::vector<std::size_t> lines;  // 1-based source line of every row
  nlohmann::json conversion = nlohmann::json::array();  // nominal.hpp's conversion records
  std::string time_column;                              // "时间 [s]": the time column as read
};

// Throws InputError (file, line, column, rule): a missing or non-increasing time column, a
// stretch <= 0, and everything csv.hpp and nominal.hpp refuse.
StretchHistory read_stretch_history(const std::filesystem::path& file,
                                    const NominalSpec& spec = {});

}  // namespace calib::io

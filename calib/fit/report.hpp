// Fit outputs, all written atomically (calib/io/atomic_file.hpp) into one folder:
//   params.json      values, bounds, free flag, std errors and 95 % intervals per parameter,
//                    stage summaries, flags, Drucker verdict (machine-readable)
//   report.md        Table-1-style table with confidence intervals, residual and R^2 per
//                    experiment, correlations, singular values, identifiability findings,
//                    Drucker verdict, failed-step count, wall time
//   report.html      report.md's content with the figures inline, one self-contained file
//                    (calib/io/html.hpp)
//   fit_<exp>.svg/.png  measured vs fitted per experiment (last stage that used it)
//   convergence.svg/.png  cost per iteration, all stages
//   tyre.k, tyre_abaqus.inp  LS-DYNA / Abaqus-CalculiX cards (calib/io/cards.hpp)
#pragma once

#include "calib/fit/calibrate.hpp"
#include "calib/fit/plot.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace calib::fit {

// Returns the files written.
std::vector<std::filesystem::path> write_outputs(const FitResult& r, const FitDefinition& def, const std::filesystem::path& dir);

std::string report_markdown(const FitResult& r, const FitDefinition& def);
// report_markdown's content as a self-contained HTML page with `figures` (write_plot_files) inline.
std::string report_html(const FitResult& r, const FitDefinition& def, const std::vector<WrittenPlot>& figures);
nlohmann::json params_json(const FitResult& r);

}  // namespace calib::fit

// `calib fit-curve --definition FILE`: the material-point history fit of a definition
// (calib/fit/history_definition.hpp), its report in the definition's output folder
// (calib/fit/history_report.hpp).
#pragma once

#include "calib/cli/command.hpp"

#include <string>

namespace calib::cli {

// Loads, fits and reports; exit code kOk when Ceres converged, kNotConverged otherwise.
// out_dir overrides the definition's output folder when not empty.
int run_history_definition(const std::string& definition, const std::string& out_dir,
                           const CommonFlags& flags);

}  // namespace calib::cli

// The report of a material-point history fit (history_fit.hpp, history_definition.hpp): what
// `calib fit-curve --definition` writes to the definition's output folder:
//   report.md            solver outcome, start and fitted parameters with 95 % intervals, R^2
//                        and misfits per curve, and where the law cannot follow the data
//   result.json          the same numbers (the --json output)
//   loops_<group>.svg    stress against stretch of every loading-unloading curve of a group
//   relaxation_ramp.svg  stress against time over the relaxation ramps
//   relaxation_hold.svg  stress against log10 of the time since the peak, over the hold
// (each plot also as .png, plot.hpp). Every file is written atomically.
//
// Example:
//   auto files = write_history_report(d.output_dir, d, r, "calib fit-curve --definition x.json");
#pragma once

#include "calib/fit/history_definition.hpp"
#include "calib/fit/history_fit.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace calib::fit {

// One finding of the misfit analysis, in words with its numbers.
struct HistoryFinding {
  std::string topic;  // "largest misfit", "unloading", "slack", "long-time relaxation", ...
  std::string text;
};

// The misfit analysis: the largest misfit, the mean signed misfit of every phase (loading,
// unloading, ramp, hold), the compression the model predicts where the film is slack, the
// relaxed fraction at the end of every hold, and the scatter of repeated tests (curves of one
// group whose peak stretches agree within 1 %) against the model's misfit.
std::vector<HistoryFinding> history_findings(const HistoryDefinition& d, const HistoryFitResult& r);

nlohmann::json history_result_json(const HistoryDefinition& d, const HistoryFitResult& r,
                                   const std::string& command);

// Writes the files listed above into `dir` (created) and returns their paths.
std::vector<std::filesystem::path> write_history_report(const std::filesystem::path& dir,
                                                        const HistoryDefinition& d,
                                                        const HistoryFitResult& r,
                                                        const std::string& command);

}  // namespace calib::fit

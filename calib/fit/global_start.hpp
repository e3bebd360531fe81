// The global phase of a stage (GlobalOptions, definition.hpp): before Levenberg-Marquardt, a
// start chosen by "multistart" (a local fit from each Latin-hypercube point and from the
// definition's own start; the lowest cost wins) or by a derivative-free NLopt algorithm on the
// cost (a failed run counts as the worst value). Every start is recorded in StageResult.
//
// Example (calibrate.cpp):
//   if (stage.optimizer.global.method != "none") z = global_start(ev, stage, z, st, {&std::cerr,
//   t0});
#pragma once

#include "calib/fit/evaluator.hpp"
#include "calib/fit/stopwatch.hpp"

#include <iosfwd>
#include <vector>

namespace calib::fit {

// Where the phase reports: one line per start (nullptr: silent), elapsed time since t0.
struct GlobalProgress {
  std::ostream* out = nullptr;
  Clock::time_point t0;
};

// The start the global phase picks from z (z itself if nothing better is found), its starts
// appended to st.global_starts. Throws std::invalid_argument unless every free parameter has
// finite bounds.
std::vector<double> global_start(Evaluator& ev, const StageDef& sd, std::vector<double> z,
                                 StageResult& st, const GlobalProgress& progress);

}  // namespace calib::fit

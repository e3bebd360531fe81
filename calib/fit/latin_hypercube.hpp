// Latin hypercube sampling of a box: the random starts of a "multistart" global phase
// (GlobalOptions, definition.hpp). n points, each coordinate's range cut into n equal strata
// with one point in each, positions inside a stratum uniform; seeded, so a fit's starts repeat.
//
// Example:
//   auto starts = latin_hypercube({0.0, -2.0}, {10.0, 20.0}, 8, 1);   // 8 points in 2-D
#pragma once

#include <vector>

namespace calib::fit {

// Latin hypercube in the box [lb, ub] (finite bounds required), seeded: reproducible starts.
std::vector<std::vector<double>> latin_hypercube(const std::vector<double>& lb,
                                                 const std::vector<double>& ub, int n,
                                                 unsigned seed);

}  // namespace calib::fit

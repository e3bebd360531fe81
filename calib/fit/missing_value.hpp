// The value of a statistic that does not exist: a variance with no residual degrees of freedom,
// the standard error of an undetermined parameter, the cost of a point whose simulation failed.
// result_json.cpp writes it as null.
#pragma once

#include <limits>

namespace calib::fit {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace calib::fit

// Shared by the specimen tests (findings, static_vs_explicit).
#pragma once

#include "specimens/specimen.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace specimens_test {

// The largest |value| of column y of a curve.
inline double peak(const calib::specimens::Curve& c, const std::string& y) {
  double p = 0;
  for (double v : c.column(y).values) p = std::max(p, std::abs(v));
  return p;
}

}  // namespace specimens_test

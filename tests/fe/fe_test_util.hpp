// Small helpers shared by the explicit-engine tests.
#pragma once

#include "calib/fe/hex8.hpp"
#include "calib/fe/mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace calib::fe::test {

inline void zero_forces(Nodes& n) {
  for (auto& c : n.f) std::fill(c.begin(), c.end(), 0.0);
}

// Kernel internal forces f_int (the set adds -f_int into nodes.f); v = 0 so no bulk viscosity.
inline std::array<std::vector<double>, 3> kernel_forces(HexSet& set, Nodes& nodes) {
  zero_forces(nodes);
  EnergyIncrement de;
  set.add_forces(nodes, 0.0, 0.0, de);
  std::array<std::vector<double>, 3> f;
  for (int d = 0; d < 3; ++d) {
    f[d] = nodes.f[d];
    for (double& x : f[d]) x = -x;
  }
  return f;
}

inline double max_abs(const std::array<std::vector<double>, 3>& f) {
  double m = 0.0;
  for (const auto& c : f)
    for (double x : c) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace calib::fe::test

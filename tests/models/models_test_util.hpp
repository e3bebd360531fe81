// Shared by the rubber-law tests of models_tests (laws, rubber_law, yeoh).
#pragma once

#include "models/tensor.hpp"

#include <limits>
#include <random>
#include <vector>

namespace models_test {

// The largest |entry| of an Eigen matrix or array: the norm the law checks compare in.
double max_abs(const auto& m) { return m.cwiseAbs().maxCoeff(); }

inline constexpr double kNoBound = std::numeric_limits<double>::infinity();

// `count` deformation gradients F = I + amplitude * U(-1, 1) per entry from a seeded generator,
// kept when det_min < det F < det_max (a reproducible sample of general deformations).
inline std::vector<calib::models::Mat3<double>> random_deformations(
    unsigned seed, std::size_t count, double amplitude, double det_min, double det_max = kNoBound) {
  using M3 = calib::models::Mat3<double>;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<M3> out;
  while (out.size() < count) {
    M3 F = M3::Identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) F(i, j) += amplitude * u(rng);
    if (F.determinant() > det_min && F.determinant() < det_max) out.push_back(F);
  }
  return out;
}

}  // namespace models_test

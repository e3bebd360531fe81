#include "calib/fit/latin_hypercube.hpp"

#include <algorithm>
#include <numeric>
#include <random>

namespace calib::fit {

std::vector<std::vector<double>> latin_hypercube(const std::vector<double>& lb,
                                                 const std::vector<double>& ub, int n,
                                                 unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t d = lb.size();
  std::vector<std::vector<double>> pts(n, std::vector<double>(d));
  for (std::size_t j = 0; j < d; ++j) {
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    for (int i = 0; i < n; ++i) pts[i][j] = lb[j] + (perm[i] + u(rng)) / n * (ub[j] - lb[j]);
  }
  return pts;
}

}  // namespace calib::fit

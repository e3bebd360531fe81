// See simulation_pool.hpp.
#include "calib/fit/simulation_pool.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace calib::fit {

std::vector<int> assign_tasks(const std::vector<double>& task_cost, int ranks) {
  if (ranks < 1) throw std::invalid_argument("assign_tasks: ranks must be >= 1");
  std::vector<std::size_t> order(task_cost.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Heaviest first; stable, so equal costs keep task order (the same on every rank).
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return task_cost[a] > task_cost[b]; });
  std::vector<double> load(static_cast<std::size_t>(ranks), 0.0);
  std::vector<int> owner(task_cost.size(), 0);
  for (std::size_t k : order) {
    const auto r =
        static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    owner[k] = static_cast<int>(r);
    load[r] += task_cost[k];
  }
  return owner;
}

}  // namespace calib::fit

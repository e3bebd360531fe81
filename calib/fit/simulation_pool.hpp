// Where the simulations of a fit run. The calibration loop (evaluator.hpp) gathers every
// simulation one Ceres evaluation needs (all experiments at the point and at its finite-
// difference neighbours, or all multi-start points) into one batch of tasks and hands the batch
// to a SimulationPool:
//   * no pool (RunOptions::pool == nullptr): all tasks run here, in one OpenMP loop;
//   * MpiPool (calib/fit/mpi_pool.hpp, builds with CALIB_MPI): every rank runs the same fit
//     and the same batches; each rank simulates its share of a batch (longest-first greedy on
//     the last measured run time of each experiment, the same choice on every rank) and the
//     results are all-gathered, so every rank holds every result and takes the same Ceres and
//     NLopt steps as a serial run, to the last bit. Rank 0 alone prints and writes outputs.
// The tasks of a batch are independent, deterministic simulations (a specimen run depends
// only on its material and settings), which is what makes the replicated driver exact.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace calib::fit {

struct SimulationTask {
  std::size_t experiment = 0;
  std::vector<double> z;  // scaled free parameters
};

struct SimulationOutcome {
  bool ok = false;
  std::vector<double> y;  // simulated ordinates at the experiment's abscissae
  long steps = 0;         // FE steps
  double volume_fraction = 0.0;
  double seconds = 0.0;  // wall time of this run (load balancing only, never a result)
  std::string error;     // when !ok
  // SimOutput's quasi-static verdict (registry.hpp), carried to every rank.
  double quasi_static_until = std::numeric_limits<double>::infinity();
  std::string quasi_static_reason;
  bool ends_early = false;
};

class SimulationPool {
 public:
  virtual ~SimulationPool() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Runs `tasks` (each through run_one, up to `threads` at a time on this rank) and returns
  // every outcome, in task order, on every rank. cost_hint[e]: expected cost of experiment e
  // (> 0), the same on every rank.
  virtual std::vector<SimulationOutcome> run(
      const std::vector<SimulationTask>& tasks, const std::vector<double>& cost_hint,
      const std::function<SimulationOutcome(const SimulationTask&)>& run_one, int threads) = 0;
};

// Longest-processing-time-first assignment of tasks with costs to `ranks` bins: task k goes to
// the least loaded rank, heaviest tasks first (ties: lower task index, lower rank). Within
// 4/3 of the optimal makespan (Graham 1969). Deterministic: every rank computes the same map.
std::vector<int> assign_tasks(const std::vector<double>& task_cost, int ranks);

}  // namespace calib::fit

// The MPI SimulationPool (simulation_pool.hpp) and the MPI session of the `calib-mpi` executable.
// Built only with -DCALIB_MPI=ON (OpenMPI from Debian: libopenmpi-dev, openmpi-bin), as the
// library calib_fit_mpi beside calib_fit; then `mpirun -np N calib-mpi fit DEF.json` spreads
// every batch of simulations over the N ranks (the serial `calib` of the same tree never uses MPI).
//
// Protocol: every rank runs the whole fit (replicated driver, simulation_pool.hpp). For each
// batch, rank r simulates the tasks assign_tasks() gives it, packs its outcomes, and one
// MPI_Allgather (sizes) + MPI_Allgatherv (bytes) on MPI_COMM_WORLD gives every rank all of
// them. A rank that dies leaves the others in the collective: OpenMPI's mpirun then stops the
// job and names the rank and its exit status; the checkpoint written after every iteration
// (rank 0) lets `calib fit --resume` continue from the last completed iteration.
//
// Example:
//   calib::fit::MpiSession mpi(argc, argv);             // main(): MPI_Init_thread .. Finalize
//   calib::fit::MpiPool pool;                           // MPI_COMM_WORLD
//   run_options.pool = pool.size() > 1 ? &pool : nullptr;
#pragma once

#include "calib/fit/simulation_pool.hpp"

namespace calib::fit {

// RAII MPI_Init_thread(MPI_THREAD_FUNNELED: OpenMP threads simulate, only the main thread
// calls MPI) / MPI_Finalize.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

class MpiPool final : public SimulationPool {
 public:
  MpiPool();  // MPI_COMM_WORLD; MPI must be initialised (MpiSession)
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<SimulationOutcome> run(
      const std::vector<SimulationTask>& tasks, const std::vector<double>& cost_hint,
      const std::function<SimulationOutcome(const SimulationTask&)>& run_one, int threads) override;

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace calib::fit

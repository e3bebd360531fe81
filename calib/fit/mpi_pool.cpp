// See mpi_pool.hpp.
#include "calib/fit/mpi_pool.hpp"

#include <mpi.h>
#include <omp.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace calib::fit {
namespace {

// Outcome <-> bytes: task index, ok, steps, volume fraction, seconds, |y|, y, |error|, error,
// quasi-static until, ends early, |reason|, reason.
template <class T> void put(std::vector<char>& b, const T& v) {
  const auto* p = reinterpret_cast<const char*>(&v);
  b.insert(b.end(), p, p + sizeof(T));
}
template <class T> T get(const char*& p, const char* end) {
  if (end - p < static_cast<std::ptrdiff_t>(sizeof(T)))
    throw std::runtime_error("MpiPool: truncated result message");
  T v;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return v;
}

void pack(std::vector<char>& b, std::size_t k, const SimulationOutcome& o) {
  put(b, static_cast<std::uint64_t>(k));
  put(b, static_cast<std::uint8_t>(o.ok));
  put(b, static_cast<std::int64_t>(o.steps));
  put(b, o.volume_fraction);
  put(b, o.seconds);
  put(b, static_cast<std::uint64_t>(o.y.size()));
  for (double v : o.y) put(b, v);
  put(b, static_cast<std::uint64_t>(o.error.size()));
  b.insert(b.end(), o.error.begin(), o.error.end());
  put(b, o.quasi_static_until);
  put(b, static_cast<std::uint8_t>(o.ends_early));
  put(b, static_cast<std::uint64_t>(o.quasi_static_reason.size()));
  b.insert(b.end(), o.quasi_static_reason.begin(), o.quasi_static_reason.end());
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

MpiPool::MpiPool() {
  int init = 0;
  MPI_Initialized(&init);
  if (!init) throw std::logic_error("MpiPool: MPI is not initialised (MpiSession)");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

std::vector<SimulationOutcome> MpiPool::run(
    const std::vector<SimulationTask>& tasks, const std::vector<double>& cost_hint,
    const std::function<SimulationOutcome(const SimulationTask&)>& run_one, int threads) {
  std::vector<double> cost(tasks.size());
  for (std::size_t k = 0; k < tasks.size(); ++k) cost[k] = cost_hint.at(tasks[k].experiment);
  const std::vector<int> owner = assign_tasks(cost, size_);
  std::vector<std::size_t> mine;
  for (std::size_t k = 0; k < tasks.size(); ++k)
    if (owner[k] == rank_) mine.push_back(k);

  std::vector<SimulationOutcome> local(mine.size());
  const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(nt)
  for (std::size_t i = 0; i < mine.size(); ++i) local[i] = run_one(tasks[mine[i]]);

  std::vector<char> send;
  for (std::size_t i = 0; i < mine.size(); ++i) pack(send, mine[i], local[i]);
  const int n_send = static_cast<int>(send.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&n_send, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "MPI_Allgather");
  long total = 0;
  for (int r = 0; r < size_; ++r) displs[r] = static_cast<int>(total), total += counts[r];
  std::vector<char> recv(static_cast<std::size_t>(total));
  check(MPI_Allgatherv(send.data(), n_send, MPI_CHAR, recv.data(), counts.data(), displs.data(),
                       MPI_CHAR, MPI_COMM_WORLD),
        "MPI_Allgatherv");

  std::vector<SimulationOutcome> out(tasks.size());
  std::vector<char> seen(tasks.size(), 0);
  const char* p = recv.data();
  const char* end = p + recv.size();
  while (p < end) {
    const auto k = static_cast<std::size_t>(get<std::uint64_t>(p, end));
    if (k >= tasks.size() || seen[k])
      throw std::runtime_error("MpiPool: bad task index in result message");
    seen[k] = 1;
    SimulationOutcome& o = out[k];
    o.ok = get<std::uint8_t>(p, end) != 0;
    o.steps = get<std::int64_t>(p, end);
    o.volume_fraction = get<double>(p, end);
    o.seconds = get<double>(p, end);
    o.y.resize(get<std::uint64_t>(p, end));
    for (double& v : o.y) v = get<double>(p, end);
    const auto ne = get<std::uint64_t>(p, end);
    if (static_cast<std::uint64_t>(end - p) < ne)
      throw std::runtime_error("MpiPool: truncated error text");
    o.error.assign(p, p + ne);
    p += ne;
    o.quasi_static_until = get<double>(p, end);
    o.ends_early = get<std::uint8_t>(p, end) != 0;
    const auto nr = get<std::uint64_t>(p, end);
    if (static_cast<std::uint64_t>(end - p) < nr)
      throw std::runtime_error("MpiPool: truncated quasi-static reason");
    o.quasi_static_reason.assign(p, p + nr);
    p += nr;
  }
  for (std::size_t k = 0; k < tasks.size(); ++k)
    if (!seen[k])
      throw std::runtime_error("MpiPool: task " + std::to_string(k) + " came back from no rank");
  return out;
}

}  // namespace calib::fit

// Cost per cable element-cycle: the 20x20x20 block of the hex benchmark
// with the paper's shared-node cords — diagonal families (i,j) -> (i+3, j+1) in every node
// layer, about 8 600 two-node tension-only cables — stretched 20 % so that every cord is taut,
// CableSet::add_forces() alone, 1 and 2 threads, median of repeats, CPU and wall time.
//   bench_cable [repeats=7] [cycles=2000]
// The cable kernel is a gather of two nodes, a length, a force and a scatter (~40 flop):
// memory-bound on the node gathers, not compute-bound like the hex.
#include "calib/fe/cable.hpp"
#include "calib/fe/mesh.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <time.h>

using namespace calib::fe;

namespace {

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double load_average() {
  double l = -1.0;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1.0;
    std::fclose(f);
  }
  return l;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 7;
  const int cycles = argc > 2 ? std::atoi(argv[2]) : 2000;

  Nodes nodes;
  const int n = 20;
  auto blk = add_block(nodes, {.nx = n, .ny = n, .nz = n, .lx = 50, .ly = 50, .lz = 50});
  CableSet cords("cords", calib::models::CableLaw<double>{250.0, 3.0}, 1.02e-3 / 1.567);
  for (int k = 0; k <= n; ++k)
    add_diagonal_cords(cords, nodes, {.ni = n + 1, .nj = n + 1, .k = 3},
                       [&](int i, int j) { return blk.node(i, j, k); });
  // Uniform 20 % stretch in x and y: every cord taut (the tension branch is the costly one).
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes.x[0][i] = 1.2 * nodes.X[0][i];
    nodes.x[1][i] = 1.2 * nodes.X[1][i];
  }
  std::printf("bench_cable: %zu cables on %zu nodes, %d cycles x %d repeats, load average %.2f\n",
              cords.size(), nodes.size(), cycles, repeats, load_average());

  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    std::vector<double> wall, cpu;
    for (int r = 0; r < repeats; ++r) {
      EnergyIncrement de;
      const double c0 = cpu_seconds();
      const auto w0 = std::chrono::steady_clock::now();
      for (int c = 0; c < cycles; ++c) {
        for (int d = 0; d < 3; ++d) std::fill(nodes.f[d].begin(), nodes.f[d].end(), 0.0);
        cords.add_forces(nodes, 1e-4 * c, 1e-4, de);
      }
      const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      const double per = 1e6 / (double(cycles) * double(cords.size()));
      wall.push_back(w * per);
      cpu.push_back((cpu_seconds() - c0) * per);
    }
    std::printf(
        "  %d thread(s): %.4f us wall, %.4f us CPU per cable element-cycle (median of %d)\n",
        threads, median(wall), median(cpu), repeats);
  }
  std::printf(
      "  check: cord force %.4f N (E A strain = %.4f N at the 20 %% in-plane stretch of an "
      "in-plane cord)\n",
      cords.force(0), 250.0 * 3.0 * 0.2);
  return 0;
}

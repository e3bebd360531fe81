// Cost per hex element-cycle of the explicit engine: a 20x20x20 block of Mooney-Rivlin F-bar
// hexes (8000 elements) under a compressive prescribed velocity (bulk viscosity active), full
// Model cycles and the HexSet force evaluation alone, 1 and 2 threads, median of repeats; the
// split form also with two Prony terms (models/prony.hpp), the viscoelastic kernel's cost.
//   bench_hex [repeats=7] [cycles=200]
//
// What limits it (measured on the 2-core AVX-512 EPYC VM, GCC 12, -O3 -march=native): the
// sum-factorised kernel does ~4.6 kflop per element-cycle (pass 0 F and J ~0.8k, cube roots
// ~0.4k, stresses and G = w detJ0 P J0^-T ~2.7k, assembly ~0.5k, step/bulk viscosity ~0.3k) and
// reads ~1.5 kB (reference data 640 B, element forces 2 x 192 B, gathers). At ~0.2 us per
// element-cycle that is ~23 Gflop/s and ~7 GB/s: compute-bound (reference data stream from L3,
// the 8000-element working set of ~12 MB exceeds L2), limited by the non-FMA share of the
// arithmetic, divisions/square roots and the 24 indirect loads per element, not by memory.
// CPU time is printed next to wall time because a shared machine (load 10-20 while other builds
// run) makes wall time measure the neighbours as much as the kernel.
#include "calib/fe/model.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <time.h>

using namespace calib::fe;

namespace {

// Process CPU time: on a shared, oversubscribed machine wall time measures the neighbours too.
double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double load_average() {  // 1-minute load average at the time of the measurement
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

struct Bench {
  Model model;
  HexSet* set = nullptr;
  explicit Bench(const RubberLaw& law, const calib::models::PronySeries<double>& prony = {}) {
    auto blk =
        add_block(model.nodes(), {.nx = 20, .ny = 20, .nz = 20, .lx = 50, .ly = 50, .lz = 50});
    distort(model.nodes(), blk.interior_nodes(), 0.3, 1);
    set = &model.add_hexes("rubber", blk.hexes, law, 1.02e-3);
    if (prony.active()) set->set_prony(prony);
    model.bc().fix(blk.face(Face::zmin), kDofAll);
    model.bc().prescribe_velocity(blk.face(Face::zmax), 2, smooth_ramp(-10.0, 0.01));
    model.initialize();
    for (int i = 0; i < 20; ++i) model.step();  // deformed, moving state
  }
};

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 7;
  const int cycles = argc > 2 ? std::atoi(argv[2]) : 200;
  const RubberLaw laws[] = {calib::models::MooneyRivlin027<double>{0.5, 4.2, 0.495},
                            calib::models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495)};
  const char* names[] = {"MAT_027", "split", "split+2 Prony"};
  calib::models::PronySeries<double> prony;
  prony.n = 2;
  prony.g = {0.25, 0.15, 0.0, 0.0};
  prony.tau = {0.01, 1.0, 1.0, 1.0};  // ms
  std::printf(
      "bench_hex: 20x20x20 = 8000 F-bar hexes (2x2x2 Gauss), batch %d, median of %d x %d cycles\n",
      HexSet::kBatch, repeats, cycles);
  for (int li = 0; li < 3; ++li)
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      Bench b(laws[li < 2 ? li : 1], li == 2 ? prony : calib::models::PronySeries<double>{});
      const double ne = static_cast<double>(b.set->size());
      std::vector<double> full, kernel, kernel_cpu, full_cpu;
      for (int r = 0; r < repeats; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        const double f0 = cpu_seconds();
        for (int c = 0; c < cycles; ++c) b.model.step();
        auto t1 = std::chrono::steady_clock::now();
        full_cpu.push_back((cpu_seconds() - f0) / (cycles * ne) * 1e6);
        full.push_back(std::chrono::duration<double>(t1 - t0).count() / (cycles * ne) * 1e6);
        Nodes& nodes = b.model.nodes();
        t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_seconds();
        for (int c = 0; c < cycles; ++c) {
          EnergyIncrement de;
          b.set->add_forces(nodes, b.model.time(), b.model.dt(), de);
        }
        t1 = std::chrono::steady_clock::now();
        kernel_cpu.push_back((cpu_seconds() - c0) / (cycles * ne) * 1e6);
        kernel.push_back(std::chrono::duration<double>(t1 - t0).count() / (cycles * ne) * 1e6);
      }
      std::printf(
          "  %-13s %d thread%s: full cycle %.4f us/element-cycle, HexSet::add_forces %.4f "
          "us/element-cycle "
          "(min %.4f / %.4f); CPU time (summed over threads) full %.4f, add_forces %.4f "
          "us/element-cycle; load %.2f\n",
          names[li], threads, threads > 1 ? "s" : " ", median(full), median(kernel),
          *std::min_element(full.begin(), full.end()),
          *std::min_element(kernel.begin(), kernel.end()), median(full_cpu), median(kernel_cpu),
          load_average());
    }
  return 0;
}

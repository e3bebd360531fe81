// Wall time of each virtual test at the paper's mesh ([KM07] §4, §5), for the targets on
// this 2-core machine: each quasi-static curve < 2 s, each impact < 5 s.
//   quasi-static: explicit fast smooth ramp on 1 and on 2 threads (SimulateOptions::threads;
//   the curve is the same), the paper's 0.5 m/s, and the static Newton path (calib/fe/static);
//   impacts: explicit on 1 and 2 threads.
// Each configuration runs `repeats` times; the median wall time is printed (noisy machines).
// Usage: bench_specimens [--repeats N] [--no-paper] [--no-static] [test ...]
#include "specimens/specimen.hpp"
#include "synthetic/synthetic.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace calib::specimens;

namespace {
struct Timed {
  Result result;
  double median = 0;
};

Timed run(const Setup& s, int threads, int repeats) {
  SimulateOptions o;
  o.threads = threads;
  std::vector<double> w;
  Timed t;
  for (int i = 0; i < repeats; ++i) {
    t.result = simulate(table1_material(), s, o);
    w.push_back(t.result.stats.wall_seconds);
  }
  std::sort(w.begin(), w.end());
  t.median = w[w.size() / 2];
  return t;
}

void report(const char* label, const Setup& s, const Timed& t, int repeats) {
  const auto& r = t.result;
  std::printf(
      "%-20s %-14s v=%5.1f m/s  steps %6ld  median wall %7.3f s (of %d)  build %.3f s  Eerr %.1e  "
      "KE/IE %.1e  "
      "hexes %zu cables %zu\n",
      to_string(s.test), label, s.speed, r.stats.steps, t.median, repeats, r.stats.build_seconds,
      r.stats.energy_error, r.stats.kinetic_internal_max, r.stats.hexes, r.stats.cables);
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  bool paper = true, with_static = true;
  int repeats = 3;
  std::vector<Test> tests;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-paper") == 0)
      paper = false;
    else if (std::strcmp(argv[i], "--no-static") == 0)
      with_static = false;
    else if (std::strcmp(argv[i], "--repeats") == 0 && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else
      tests.push_back(test_from_string(argv[i]));
  }
  if (tests.empty())
    tests = {Test::tension_x,         Test::tension_y,
             Test::compression_prism, Test::compression_cylinder,
             Test::drop_hammer,       Test::gas_gun};
  int over = 0;
  for (Test t : tests) {
    const bool impact = is_impact(t);
    const double target = impact ? 5.0 : 2.0;
    const Setup f = Setup::fast(t);
    const Timed one = run(f, 1, repeats), two = run(f, 2, repeats);
    report(impact ? "impact 1 thr" : "fast 1 thr", f, one, repeats);
    report(impact ? "impact 2 thr" : "fast 2 thr", f, two, repeats);
    if (std::min(one.median, two.median) > target) ++over;
    if (paper && !impact) report("0.5m/s 1 thr", Setup::paper(t), run(Setup::paper(t), 1, 1), 1);
    if (with_static && !impact && t != Test::compression_cylinder) {
      Setup st = f;
      st.solver = Solver::static_equilibrium;
      report("static Newton", st, run(st, 0, 1), 1);
    }
  }
  std::printf(
      "%d test(s) over target (best of 1 and 2 threads; quasi-static fast < 2 s, impact < 5 s)\n",
      over);
  return 0;
}

// Wall time of each virtual test at the paper's mesh: explicit at the paper's 0.5 m/s and the
// fast smooth ramp (quasi-static tests), and the two impacts ([KM07] §4, §5). Targets on this
// 2-core machine: each quasi-static fast curve < 2 s, each impact < 5 s.
// Usage: bench_specimens [--no-paper] [test ...]
#include "specimens/specimen.hpp"
#include "specimens/synthetic.hpp"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace calib::specimens;

namespace {
void report(const char* label, const Setup& s, const Result& r) {
  const auto& c = r.curve;
  const std::string y = is_impact(s.test) ? "load" : "stress";
  double peak = 0;
  for (double v : c.column(y).values) peak = std::max(peak, v);
  std::printf("%-22s %-6s v=%5.1f m/s  steps %7ld  wall %7.3f s (build %.3f)  dt0 %.3g us  Eerr %.2e  KE/IE %.2e (raw %.2e)  "
              "peak %s %.4g  r %.4f  rho/rho0 %.4f  angle %.2f  hexes %zu cables %zu\n",
              to_string(s.test), label, s.speed, r.stats.steps, r.stats.wall_seconds, r.stats.build_seconds,
              r.stats.dt_first * 1e3, r.stats.energy_error, r.stats.kinetic_internal_max, r.stats.kinetic_internal_raw_max, y.c_str(), peak,
              r.stats.volume_fraction, r.stats.reduced_density / 1.02e-3, r.stats.cord_angle_deg, r.stats.hexes,
              r.stats.cables);
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  bool paper = true;
  std::vector<Test> tests;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-paper") == 0) paper = false;
    else tests.push_back(test_from_string(argv[i]));
  }
  if (tests.empty())
    tests = {Test::tension_x, Test::tension_y, Test::compression_prism, Test::compression_cylinder, Test::drop_hammer,
             Test::gas_gun};
  const auto m = table1_material();
  int slow = 0;
  for (Test t : tests) {
    const Setup f = Setup::fast(t);
    const Result rf = simulate(m, f);
    report(is_impact(t) ? "impact" : "fast", f, rf);
    if (rf.stats.wall_seconds > (is_impact(t) ? 5.0 : 2.0)) ++slow;
    if (paper && !is_impact(t)) {
      const Setup p = Setup::paper(t);
      report("0.5m/s", p, simulate(m, p));
    }
  }
  std::printf("%d run(s) over target (quasi-static fast < 2 s, impact < 5 s)\n", slow);
  return 0;
}

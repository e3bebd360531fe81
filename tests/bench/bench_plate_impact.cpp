// Cost of the [KM07] section 7 plate impact (validation/plate_impact.hpp: 135 m/s ribbon, Table 1
// material) up to a chosen end time, for profiling: the CLI run (`calib validate plate-impact`)
// needs the whole program, this needs calib_specimens only, and a short end time keeps
// callgrind runs to a minute:
//   valgrind --tool=callgrind bench_plate_impact 0.3        (configure with -DCALIB_NATIVE=OFF:
//                                                            valgrind has no AVX-512)
//   bench_plate_impact [t_end_ms=3.5] [model]
// Prints steps, CPU and wall seconds (the machine is shared: CPU and instruction counts are the
// figures to compare, docs/validation-plate-impact.md "Cost"), and the energy error and
// penetration. `model`: the bare fe::Model::run of the built model instead (no per-cycle history
// callback), also printing how often the contact search grid was rebuilt.
#include "validation/plate_impact.hpp"

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

int main(int argc, char** argv) {
  calib::specimens::PlateImpactSetup s = calib::specimens::PlateImpactSetup::paper();
  if (argc > 1) s.t_end = std::atof(argv[1]);
  if (!(s.t_end > 0)) {
    std::fprintf(stderr, "usage: bench_plate_impact [t_end_ms > 0]\n");
    return 2;
  }
  s.vtu_times.clear();
  if (argc > 2 && std::string(argv[2]) == "model") {
    auto b = calib::specimens::build_plate_impact(calib::models::MaterialSet{}, s);
    const std::clock_t c0 = std::clock();
    const auto st = b.model.run(s.t_end);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf(
        "plate impact model to %.3f ms: %ld steps, CPU %.2f s, wall %.2f s; contact grid built %ld "
        "times; "
        "penetration %.3f %% of t\n",
        s.t_end, st.steps, cpu, st.wall_seconds, b.contact->grid_builds(),
        100 * b.contact->max_penetration_ratio());
    return 0;
  }
  const std::clock_t c0 = std::clock();
  const auto r = calib::specimens::run_plate_impact(calib::models::MaterialSet{}, s);
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf(
      "plate impact to %.3f ms: %ld steps, CPU %.2f s, wall %.2f s (%.1f us CPU / step); energy "
      "error %.4f %%, "
      "penetration %.3f %% of t\n",
      s.t_end, r.steps, cpu, r.wall_seconds, 1e6 * cpu / static_cast<double>(r.steps),
      100 * r.energy_error, 100 * r.max_penetration_ratio);
  return 0;
}

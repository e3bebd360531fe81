// Full Model::step cost outside the hex kernel: (a) a single hex (the fit's homogeneous block,
// 1 element) and (b) the tension_x specimen (33 x 9 x 6 hexes + shared-node cords, Setup::fast).
// Prints CPU and wall time per step (median of repeats), the kernel-only share (HexSet::add_forces)
// and the 1-minute load average, because the machine is shared: compare callgrind instruction
// counts (valgrind --tool=callgrind bench_step hex1 2000 1) and CPU time.
//   bench_step [which=all|hex1|block] [steps=2000] [repeats=5]
#include "calib/fe/model.hpp"
#include "specimens/specimen.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <time.h>

using namespace calib::fe;

namespace {

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double load_average() {
  std::ifstream in("/proc/loadavg");
  double l = -1.0;
  in >> l;
  return l;
}

HexSet* first_hexset(Model& m) {
  for (const auto& s : m.sets())
    if (auto* h = dynamic_cast<HexSet*>(s.get())) return h;
  return nullptr;
}

// Steps `model` in repeats of `steps` cycles; reports CPU/wall us per step, full and kernel only.
void measure(const char* label, Model& model, int steps, int repeats) {
  HexSet* hs = first_hexset(model);
  std::vector<double> full_cpu, full_wall, kern_cpu;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    for (int i = 0; i < steps; ++i) model.step();
    full_cpu.push_back((cpu_seconds() - c0) / steps * 1e6);
    full_wall.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps * 1e6);
    if (hs) {
      Nodes& nodes = model.nodes();
      const double k0 = cpu_seconds();
      for (int i = 0; i < steps; ++i) {
        EnergyIncrement de;
        for (auto& f : nodes.f) std::fill(f.begin(), f.end(), 0.0);
        hs->add_forces(nodes, model.time(), model.dt(), de);
      }
      kern_cpu.push_back((cpu_seconds() - k0) / steps * 1e6);
    }
  }
  const double ne = hs ? static_cast<double>(hs->size()) : 0.0;
  const double kc = kern_cpu.empty() ? 0.0 : median(kern_cpu);
  std::printf(
      "%-28s %5zu nodes %5.0f hexes: full step CPU %9.3f us (wall %9.3f), HexSet::add_forces CPU "
      "%9.3f us, "
      "outside the hex set %9.3f us/step (%.3f us/element-step overall); load %.2f\n",
      label, model.nodes().size(), ne, median(full_cpu), median(full_wall), kc,
      median(full_cpu) - kc, ne > 0 ? median(full_cpu) / ne : 0.0, load_average());
  std::fflush(stdout);
}

// Bit pattern digest of x, v and the energies after `steps` cycles (before/after comparisons).
void digest(const char* label, Model& model, int steps) {
  for (int i = 0; i < steps; ++i) model.step();
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&](double d) {
    std::uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    h = (h ^ u) * 1099511628211ull;
  };
  for (int d = 0; d < 3; ++d)
    for (std::size_t i = 0; i < model.nodes().size(); ++i) {
      mix(model.nodes().x[d][i]);
      mix(model.nodes().v[d][i]);
    }
  const auto& e = model.energies();
  std::printf("%-16s digest %016llx  t %.17g  KE %.17g IE %.17g EXT %.17g\n", label,
              static_cast<unsigned long long>(h), model.time(), e.kinetic, e.internal, e.external);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string which = argc > 1 ? argv[1] : "all";
  const int steps = argc > 2 ? std::atoi(argv[2]) : 2000;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;
  const calib::models::MooneyRivlin027<double> law{0.5, 4.2, 0.495};
  if (which == "hash") {
    Model model;
    auto blk = add_block(model.nodes(), {.nx = 1, .ny = 1, .nz = 1, .lx = 1, .ly = 1, .lz = 1});
    model.add_hexes("block", blk.hexes, law, 1.02e-3);
    model.bc().fix(blk.face(Face::xmin), kDofX);
    model.bc().fix(blk.face(Face::ymin), kDofY);
    model.bc().fix(blk.face(Face::zmin), kDofZ);
    model.bc().prescribe_velocity(blk.face(Face::xmax), 0, smooth_ramp(0.2, 0.05));
    digest("1 hex", model, steps);
    Model bar;  // 100 hexes: three full batches and a 4-element tail
    auto bb = add_block(bar.nodes(), {.nx = 1, .ny = 1, .nz = 100, .lx = 0.5, .ly = 0.5, .lz = 50});
    bar.add_hexes("bar", bb.hexes, law, 1.02e-3, BulkViscosity{0.0, 0.0});
    bar.bc().fix(bb.all_nodes(), kDofX | kDofY);
    bar.bc().fix(bb.face(Face::zmin), kDofZ);
    bar.set_initial_velocity(bb.all_nodes(), {0, 0, -1.0});
    digest("bar 1x1x100", bar, steps);
    auto built =
        calib::specimens::build(calib::models::MaterialSet{},
                                calib::specimens::Setup::fast(calib::specimens::Test::tension_x));
    digest("tension_x", built.model, steps);
    return 0;
  }
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    if (which == "all" || which == "hex1") {
      // The fit's homogeneous block with one cell: symmetric on three faces, pulled in x.
      Model model;
      auto blk = add_block(model.nodes(), {.nx = 1, .ny = 1, .nz = 1, .lx = 1, .ly = 1, .lz = 1});
      model.add_hexes("block", blk.hexes, law, 1.02e-3);
      model.bc().fix(blk.face(Face::xmin), kDofX);
      model.bc().fix(blk.face(Face::ymin), kDofY);
      model.bc().fix(blk.face(Face::zmin), kDofZ);
      model.bc().prescribe_velocity(blk.face(Face::xmax), 0, smooth_ramp(1e-3, 1.0));
      model.options().energy_error_limit = 0.0;
      model.initialize();
      const std::string label =
          "1 hex, " + std::to_string(threads) + " thread" + (threads > 1 ? "s" : "");
      measure(label.c_str(), model, steps, repeats);
    }
    if (which == "all" || which == "block") {
      auto built =
          calib::specimens::build(calib::models::MaterialSet{},
                                  calib::specimens::Setup::fast(calib::specimens::Test::tension_x));
      built.model.initialize();
      const std::string label =
          "tension_x block, " + std::to_string(threads) + " thread" + (threads > 1 ? "s" : "");
      measure(label.c_str(), built.model, std::max(1, steps / 10), repeats);
    }
    if (threads == 1 && std::getenv("BENCH_STEP_ONE_THREAD")) break;
  }
  return 0;
}

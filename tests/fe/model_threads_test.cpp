// Results must not depend on the number of OpenMP threads: element forces are gathered node by
// node in a fixed order and every reduction is serial, so 1 and 2 threads agree to the bit.
#include "calib/fe/model.hpp"

#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <cstdio>

using namespace calib::fe;

namespace {

struct Snapshot {
  std::array<std::vector<double>, 3> x, v;
  double e_int = 0, e_kin = 0, reaction = 0;
};

Snapshot run(int threads) {
  omp_set_num_threads(threads);
  Model model;
  // 12^3 hexes, 2197 nodes: both the element loop and the node gather take their parallel path.
  auto blk = add_block(model.nodes(), {.nx = 12, .ny = 12, .nz = 12, .lx = 12, .ly = 12, .lz = 12});
  distort(model.nodes(), blk.interior_nodes(), 0.2, 11);
  model.add_hexes("rubber", blk.hexes, calib::models::MooneyRivlin027<double>{0.5, 4.2, 0.495},
                  1.02e-3);
  model.bc().fix(blk.face(Face::zmin), kDofAll);
  const NodeSet top = blk.face(Face::zmax);
  model.bc().prescribe_velocity(
      top, 2, smooth_ramp(-20.0, 0.005));  // fast compression: bulk viscosity active
  for (Index n : blk.all_nodes()) model.nodes().v[0][n] = 0.5 * std::sin(model.nodes().X[2][n]);
  model.run(0.02);
  Snapshot s;
  s.x = model.nodes().x;
  s.v = model.nodes().v;
  s.e_int = model.energies().internal;
  s.e_kin = model.energies().kinetic;
  s.reaction = model.reaction(top)[2];
  omp_set_num_threads(omp_get_num_procs());
  return s;
}

}  // namespace

TEST_CASE("1 and 2 threads give identical results", "[model][threads]") {
  const Snapshot a = run(1), b = run(2);
  double dmax = 0.0, scale = 0.0;
  for (int d = 0; d < 3; ++d)
    for (std::size_t i = 0; i < a.x[d].size(); ++i) {
      dmax = std::max({dmax, std::abs(a.x[d][i] - b.x[d][i]), std::abs(a.v[d][i] - b.v[d][i])});
      scale = std::max({scale, std::abs(a.x[d][i]), std::abs(a.v[d][i])});
    }
  std::printf(
      "threads: max |x1 - x2|, |v1 - v2| = %.3e (scale %.3e); E_int %.17g vs %.17g; reaction %.17g "
      "vs %.17g\n",
      dmax, scale, a.e_int, b.e_int, a.reaction, b.reaction);
  CHECK(a.e_int > 0.0);
  CHECK(dmax <= 1e-12 * scale);
  CHECK(std::abs(a.e_int - b.e_int) <= 1e-12 * std::abs(a.e_int));
  CHECK(std::abs(a.reaction - b.reaction) <= 1e-12 * std::abs(a.reaction));
  CHECK(dmax == 0.0);  // in fact bit-identical by construction
}

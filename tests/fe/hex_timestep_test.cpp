// The stable step of HexSet must not exceed the true critical step 2 / omega_max of the
// assembled lumped-mass system, found here by power iteration on the kernel's own (finite-
// difference linearised) forces. Also documents how far LS-DYNA's V / A_max is from it.
#include "calib/fe/hex8.hpp"
#include "calib/fe/mesh.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>

using namespace calib::fe;

namespace {

// omega_max^2 of M^-1 K at the reference state (free body: rigid modes have omega = 0).
double omega_max(const Block& blk, Nodes& nodes, HexSet& set, int iterations) {
  const std::size_t n = nodes.size();
  std::vector<double> m(n, 0.0);
  set.add_mass(m);
  std::vector<double> u(3 * n);
  std::mt19937 gen(1);
  for (double& x : u) x = gen() / 4294967295.0 - 0.5;
  const double eps = 1e-7;
  double lam = 0.0;
  (void)blk;
  for (int it = 0; it < iterations; ++it) {
    double nrm = 0.0;
    for (double x : u) nrm += x * x;
    nrm = std::sqrt(nrm);
    for (int d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < n; ++i) {
        u[3 * i + d] /= nrm;
        nodes.x[d][i] = nodes.X[d][i] + eps * u[3 * i + d];
        nodes.f[d][i] = 0.0;
      }
    EnergyIncrement de;
    set.add_forces(nodes, 0.0, 0.0, de);
    double num = 0.0, den = 0.0;
    for (int d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < n; ++i) {
        const double k = -nodes.f[d][i] / eps;
        num += u[3 * i + d] * k;
        den += m[i] * u[3 * i + d] * u[3 * i + d];
        u[3 * i + d] = k / m[i];
      }
    lam = num / den;
  }
  for (int d = 0; d < 3; ++d) nodes.x[d] = nodes.X[d];
  return std::sqrt(lam);
}

}  // namespace

TEST_CASE("stable step is below the critical step of the assembled system", "[hex][timestep]") {
  const calib::models::MooneyRivlin027<double> law{0.5, 4.2, 0.495};
  const double rho = 1.02e-3, c = std::sqrt((law.bulk_modulus() + 4.0 / 3.0 * law.shear_modulus()) / rho);
  for (int n : {1, 4}) {
    Nodes nodes;
    auto blk = add_block(nodes, {.nx = n, .ny = n, .nz = n, .lx = double(n), .ly = double(n), .lz = double(n)});
    HexSet set("r", nodes, blk.hexes, law, rho, {0, 0});
    const double crit = 2.0 / omega_max(blk, nodes, set, 1500);
    const double dt_bound = set.stable_dt(nodes);
    set.set_step_estimate(StepEstimate::lsdyna_face);
    const double dt_face = set.stable_dt(nodes);
    std::printf("timestep %dx%dx%d (h = 1 mm): critical %.4f h/c, element bound %.4f h/c, LS-DYNA V/A_max %.4f h/c\n", n,
                n, n, crit * c, dt_bound * c, dt_face * c);
    CHECK(dt_bound <= crit);
    CHECK(dt_bound > 0.5 * crit);  // and not absurdly small
    CHECK(dt_face == Approx(1.0 / c).epsilon(1e-12));
  }
}

// The stable step of HexSet must not exceed the true critical step 2 / omega_max of the
// assembled lumped-mass system, found here by power iteration on the kernel's own (finite-
// difference linearised) forces. Also documents how far LS-DYNA's V / A_max is from it.
#include "calib/fe/hex8.hpp"
#include "calib/fe/mesh.hpp"
#include "calib/fe/model.hpp"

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
  const double rho = 1.02e-3,
               c = std::sqrt((law.bulk_modulus() + 4.0 / 3.0 * law.shear_modulus()) / rho);
  for (int n : {1, 4}) {
    Nodes nodes;
    auto blk = add_block(
        nodes, {.nx = n, .ny = n, .nz = n, .lx = double(n), .ly = double(n), .lz = double(n)});
    HexSet set("r", nodes, blk.hexes, law, rho, {0, 0});
    const double crit = 2.0 / omega_max(blk, nodes, set, 1500);
    const double dt_bound = set.stable_dt(nodes);
    set.set_step_estimate(StepEstimate::lsdyna_face);
    const double dt_face = set.stable_dt(nodes);
    std::printf(
        "timestep %dx%dx%d (h = 1 mm): critical %.4f h/c, element bound %.4f h/c, LS-DYNA V/A_max "
        "%.4f h/c\n",
        n, n, n, crit * c, dt_bound * c, dt_face * c);
    CHECK(dt_bound <= crit);
    CHECK(dt_bound > 0.5 * crit);  // and not absurdly small
    CHECK(dt_face == Approx(1.0 / c).epsilon(1e-12));
  }
}

namespace {

// omega_max^2 of M^-1 K linearised about the current state x0 (not only X), power iteration
// on the kernel's forces: the independent reference for the Lanczos estimate.
double omega_max_at(Nodes& nodes, HexSet& set, int iterations) {
  const std::size_t n = nodes.size();
  const auto x0 = nodes.x;
  std::vector<double> m(n, 0.0);
  set.add_mass(m);
  const auto forces = [&](std::array<std::vector<double>, 3>& f) {
    for (int d = 0; d < 3; ++d) std::fill(nodes.f[d].begin(), nodes.f[d].end(), 0.0);
    EnergyIncrement de;
    set.add_forces(nodes, 0.0, 0.0, de);
    f = nodes.f;
  };
  std::array<std::vector<double>, 3> f0, f1;
  forces(f0);
  std::vector<double> u(3 * n);
  std::mt19937 gen(7);
  for (double& x : u) x = gen() / 4294967295.0 - 0.5;
  const double eps = 1e-7;
  double lam = 0.0;
  for (int it = 0; it < iterations; ++it) {
    double nrm = 0.0;
    for (double x : u) nrm += x * x;
    nrm = std::sqrt(nrm);
    for (int d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < n; ++i) {
        u[3 * i + d] /= nrm;
        nodes.x[d][i] = x0[d][i] + eps * u[3 * i + d];
      }
    forces(f1);
    double num = 0.0, den = 0.0;
    for (int d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < n; ++i) {
        const double k = -(f1[d][i] - f0[d][i]) / eps;
        num += u[3 * i + d] * k;
        den += m[i] * u[3 * i + d] * u[3 * i + d];
        u[3 * i + d] = k / m[i];
      }
    lam = num / den;
  }
  nodes.x = x0;
  return std::sqrt(lam);
}

struct Case {
  const char* name;
  int nx, ny, nz;
  double lx, ly, lz;
  double distortion;              // of interior nodes, fraction of h
  std::array<double, 3> stretch;  // homogeneous deformation applied to x (principal stretches)
};

}  // namespace

TEST_CASE(
    "global Lanczos step: below the critical step on distorted, stretched and compressed meshes",
    "[hex][timestep]") {
  const calib::models::MooneyRivlin027<double> law{0.5, 4.2, 0.495};
  const double rho = 1.02e-3;
  const Case cases[] = {
      {"1 hex", 1, 1, 1, 1, 1, 1, 0.0, {1, 1, 1}},
      {"6x6x6 cube", 6, 6, 6, 6, 6, 6, 0.0, {1, 1, 1}},
      {"6x6x6 distorted 25 %", 6, 6, 6, 6, 6, 6, 0.25, {1, 1, 1}},
      {"8x4x3 aspect 3", 8, 4, 3, 24, 4, 3, 0.0, {1, 1, 1}},
      {"6x6x6 stretched 1.6 in x", 6, 6, 6, 6, 6, 6, 0.2, {1.6, 0.8, 0.8}},
      {"6x6x6 compressed 0.6 in z", 6, 6, 6, 6, 6, 6, 0.2, {1.25, 1.25, 0.6}},
      {"6x6x6 volume 0.97", 6, 6, 6, 6, 6, 6, 0.2, {0.99, 0.99, 0.99}},
  };
  for (const Case& c : cases) {
    Nodes nodes;
    auto blk =
        add_block(nodes, {.nx = c.nx, .ny = c.ny, .nz = c.nz, .lx = c.lx, .ly = c.ly, .lz = c.lz});
    if (c.distortion > 0) {
      distort(nodes, blk.interior_nodes(), c.distortion, 3);
      nodes.X = nodes.x;
    }
    for (int d = 0; d < 3; ++d)
      for (auto& x : nodes.x[d]) x *= c.stretch[d];
    HexSet set("r", nodes, blk.hexes, law, rho, {0, 0});
    const double crit = 2.0 / omega_max_at(nodes, set, 3000);
    double elem = 0.0;
    const double lanczos = set.lanczos_critical_step(nodes, elem);
    const double used = GlobalStepOptions{}.safety * lanczos;  // before TSSFAC
    std::printf(
        "timestep %-26s critical (power, 3000 it) %.5g ms, Lanczos %.5g (%+.2f %%), element bound "
        "%.5g: "
        "global/element %.3f, used step / critical %.3f\n",
        c.name, crit, lanczos, 100 * (lanczos / crit - 1), elem, lanczos / elem, used / crit);
    CHECK(elem <= crit);
    // The Lanczos value agrees with the independent power iteration ...
    CHECK(lanczos == Approx(crit).epsilon(0.02));
    // ... and the step used (safety 0.95, before TSSFAC) is below the critical step.
    CHECK(used < crit);
  }
}

TEST_CASE("global Lanczos step: free vibration at TSSFAC 0.9 stays stable and conserves energy",
          "[hex][timestep]") {
  const calib::models::MooneyRivlin027<double> law{0.5, 4.2, 0.495};
  // Three initial velocity fields on a distorted free block:
  //   noise:   random nodal velocities (every mode, the highest included): an unstable step grows
  //            the highest mode exponentially; KE + IE of the central-difference scheme then
  //            only fluctuates (by O((omega dt)^2) for the top modes), it must not grow;
  //   smooth:  a low shear mode: the balance must hold as with the element bound;
  //   squeeze: v_z = -0.4 z / lz: the block swings through compressed and stretched
  //            states (volume +-1 %, the step and its ratio change, refreshes triggered).
  enum Field { noise, smooth, squeeze };
  double err_element = 0.0;
  for (Field field : {noise, smooth, squeeze})
    for (StepEstimate est : {StepEstimate::element_bound, StepEstimate::global_lanczos}) {
      Model model(ModelOptions{.tssfac = 0.9, .energy_error_limit = 0.0});
      auto blk = add_block(model.nodes(), {.nx = 6, .ny = 5, .nz = 4, .lx = 6, .ly = 5, .lz = 4});
      distort(model.nodes(), blk.interior_nodes(), 0.25, 5);
      auto& set = model.add_hexes("rubber", blk.hexes, law, 1.02e-3, {0, 0});
      set.set_global_step_options({.refresh_steps = 200});
      auto& nd = model.nodes();
      std::mt19937 gen(11);
      const auto rnd = [&] { return gen() / 4294967295.0 - 0.5; };
      for (std::size_t i = 0; i < nd.size(); ++i) {
        const double z = nd.X[2][i];
        if (field == noise)
          for (int d = 0; d < 3; ++d) nd.v[d][i] = 0.05 * rnd();
        if (field == smooth) nd.v[0][i] = 0.05 * std::sin(M_PI * z / 4.0);
        if (field == squeeze) {
          nd.v[2][i] = -0.4 * (z - 2.0) / 4.0;
        }
      }
      model.initialize();
      const double dt_elem = 0.9 * set.stable_dt(nd);  // element bound at the start
      set.set_step_estimate(est);
      const int nsteps = 4000;
      double e_first = 0, e_last = 0, dt_min = 1e300, dt_max = 0;
      for (int s = 0; s < nsteps; ++s) {
        const double dt = model.step();
        dt_min = std::min(dt_min, dt);
        dt_max = std::max(dt_max, dt);
        const double e = model.energies().kinetic + model.energies().internal;
        if (s >= 10 && s < nsteps / 2) e_first = std::max(e_first, e);
        if (s >= nsteps / 2) e_last = std::max(e_last, e);
      }
      const double err = model.energies().relative_error();
      std::printf(
          "free vibration %-7s %-7s: dt %.4g-%.4g ms = %.2f-%.2f x element bound, %ld Lanczos runs "
          "(%ld "
          "evaluations in %ld steps), last ratio %.3f, max KE + IE second half / first half %.5f, "
          "balance error "
          "%.2e\n",
          field == noise    ? "noise"
          : field == smooth ? "smooth"
                            : "squeeze",
          est == StepEstimate::global_lanczos ? "global" : "element", dt_min, dt_max,
          dt_min / dt_elem, dt_max / dt_elem, set.global_step_runs(), set.global_step_evaluations(),
          model.steps(), set.global_step_ratio(), e_last / e_first, err);
      CHECK(std::isfinite(e_last));
      CHECK(e_last < 1.02 * e_first);                                          // no growth
      if (est == StepEstimate::global_lanczos) CHECK(dt_min > 1.3 * dt_elem);  // the point of it
      if (field == smooth) CHECK(err < 1e-3);
      // Squeeze: violent (0.1 mm/ms ends on a near-incompressible distorted block), the balance
      // error is O(dt^2) and already 2.9 % with the element bound; the 1.61 x larger step may
      // raise it by at most its square.
      if (est == StepEstimate::element_bound) err_element = err;
      if (field == squeeze && est == StepEstimate::global_lanczos)
        CHECK(err < 1.61 * 1.61 * err_element);
    }
}

// Exact element stiffnesses of the static path against central differences of the explicit
// engine's own forces: the F-bar hex (hex8_stiffness.hpp vs HexSet::add_forces, both Mooney-
// Rivlin forms, nu = 0.495 and 0.4999, a distorted and strongly deformed element) and the
// tension-only cable (CableSet::stiffness_block vs CableSet::add_forces: linear, preloaded,
// tabulated on several segments, slack). Every measured error is printed.
#include "calib/fe/cable.hpp"
#include "calib/fe/hex8.hpp"
#include "calib/fe/hex8_stiffness.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>

using namespace calib::fe;

namespace {

double frob(const std::vector<double>& a) {
  double s = 0.0;
  for (double v : a) s += v * v;
  return std::sqrt(s);
}

struct OneHex {
  Nodes nodes;
  std::unique_ptr<HexSet> set;
  HexCoords X{}, x{};
};

// A unit-ish hex with its corners moved at random (distorted reference), then a strong
// homogeneous deformation (stretch 1.6 with shear and compression) plus a random nodal
// perturbation, so that J varies over the Gauss points and theta != J.
OneHex make_hex(const RubberLaw& law, std::uint32_t seed) {
  OneHex h;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  constexpr int sgn[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                             {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  const double size[3] = {2.2, 2.3, 1.7};
  const double Fm[3][3] = {{1.6, 0.35, -0.1}, {-0.2, 0.78, 0.25}, {0.08, -0.15, 0.85}};
  for (int a = 0; a < 8; ++a) {
    double Xa[3];
    for (int i = 0; i < 3; ++i) Xa[i] = 0.5 * size[i] * sgn[a][i] + 0.18 * size[i] * U(rng);
    h.nodes.add(Xa[0], Xa[1], Xa[2]);
    for (int i = 0; i < 3; ++i) {
      h.X[a][i] = Xa[i];
      double xi = 0.0;
      for (int j = 0; j < 3; ++j) xi += Fm[i][j] * Xa[j];
      h.x[a][i] = xi + 0.12 * U(rng);
      h.nodes.x[i][a] = h.x[a][i];
    }
  }
  h.set = std::make_unique<HexSet>("one", h.nodes, HexConnectivity{Hex{0, 1, 2, 3, 4, 5, 6, 7}},
                                   law, 1.02e-3);
  return h;
}

// Internal force of the element as the explicit engine computes it (add_forces subtracts it).
std::vector<double> kernel_force(OneHex& h) {
  for (auto& f : h.nodes.f) std::fill(f.begin(), f.end(), 0.0);
  EnergyIncrement de;
  h.set->add_forces(h.nodes, 0.0, 0.0, de);
  std::vector<double> f(24);
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) f[3 * a + i] = -h.nodes.f[i][a];
  return f;
}

struct HexCheck {
  double fd_err = 0.0, sym_err = 0.0, force_err = 0.0, theta = 0.0, jmin = 0.0, jmax = 0.0;
};

HexCheck check_hex(const RubberLaw& law, std::uint32_t seed) {
  OneHex h = make_hex(law, seed);
  HexMatrix K;
  HexVector fe;
  REQUIRE(hex_element_stiffness(law, h.X, h.x, K, &fe));
  HexCheck c;
  // The closed-form force equals the kernel's (same tau as the kernel's S).
  const std::vector<double> fk = kernel_force(h);
  std::vector<double> df(24);
  for (int r = 0; r < 24; ++r) df[r] = fe[r] - fk[r];
  c.force_err = frob(df) / frob(fk);
  // Central differences of the kernel force, column by column.
  const double step = 1e-6 * 2.0;
  std::vector<double> Kfd(576), dK(576), Ks(576), Kv(K.begin(), K.end());
  for (int b = 0; b < 8; ++b)
    for (int j = 0; j < 3; ++j) {
      const double x0 = h.nodes.x[j][b];
      h.nodes.x[j][b] = x0 + step;
      const auto fp = kernel_force(h);
      h.nodes.x[j][b] = x0 - step;
      const auto fm = kernel_force(h);
      h.nodes.x[j][b] = x0;
      for (int r = 0; r < 24; ++r) Kfd[r * 24 + 3 * b + j] = (fp[r] - fm[r]) / (2 * step);
    }
  for (int k = 0; k < 576; ++k) dK[k] = K[k] - Kfd[k];
  for (int r = 0; r < 24; ++r)
    for (int s = 0; s < 24; ++s) Ks[r * 24 + s] = K[r * 24 + s] - K[s * 24 + r];
  c.fd_err = frob(dK) / frob(Kfd);
  c.sym_err = frob(Ks) / frob(Kv);
  const auto th = h.set->element_volume_ratio(h.nodes);
  c.theta = th[0];
  return c;
}

}  // namespace

TEST_CASE("hex element stiffness equals central differences of HexSet::add_forces",
          "[fe_static][stiffness]") {
  struct Case {
    const char* name;
    RubberLaw law;
  };
  const Case cases[] = {
      {"MAT_027 nu 0.495", calib::models::MooneyRivlin027<double>{0.5, 4.2, 0.495}},
      {"MAT_027 nu 0.4999", calib::models::MooneyRivlin027<double>{0.5, 4.2, 0.4999}},
      {"MAT_027 A1 < 0", calib::models::MooneyRivlin027<double>{-0.3, 6.9, 0.495}},
      {"split nu 0.495", calib::models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495)},
      {"split nu 0.4999", calib::models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.4999)},
      {"Yeoh nu 0.495", calib::models::Yeoh<double>::from_nu(0.9, -0.05, 0.01, 0.495)},
      {"Yeoh C30 < 0", calib::models::Yeoh<double>::from_nu(0.6, 0.08, -0.002, 0.4999)},
  };
  for (const Case& cs : cases)
    for (std::uint32_t seed : {1u, 2u, 3u}) {
      const HexCheck c = check_hex(cs.law, seed);
      std::printf(
          "[hex stiffness] %-18s seed %u: theta %.3f, |K - K_fd|_F / |K_fd|_F = %.2e, |K - K^T|_F "
          "/ |K|_F = %.1e, "
          "|f - f_kernel| / |f| = %.1e\n",
          cs.name, seed, c.theta, c.fd_err, c.sym_err, c.force_err);
      CHECK(c.fd_err <= 1e-6);
      CHECK(c.sym_err <= 1e-12);
      CHECK(c.force_err <= 1e-12);
    }
}

TEST_CASE(
    "hex element stiffness at the reference state is the small-strain stiffness (no rigid-body "
    "stiffness)",
    "[fe_static][stiffness]") {
  // Rigid translations are in the null space at any state; at X = x also rigid rotations.
  const RubberLaw law = calib::models::MooneyRivlin027<double>{0.5, 4.2, 0.495};
  OneHex h = make_hex(law, 5);
  HexMatrix K;
  REQUIRE(hex_element_stiffness(law, h.X, h.X, K));
  double kmax = 0.0, worst = 0.0;
  for (double v : K) kmax = std::max(kmax, std::abs(v));
  for (int mode = 0; mode < 6; ++mode) {
    HexVector u{};
    for (int a = 0; a < 8; ++a) {
      if (mode < 3)
        u[3 * a + mode] = 1.0;
      else {  // rotation about axis mode - 3: omega x X
        const int ax = mode - 3, i = (ax + 1) % 3, j = (ax + 2) % 3;
        u[3 * a + i] = -h.X[a][j];
        u[3 * a + j] = h.X[a][i];
      }
    }
    for (int r = 0; r < 24; ++r) {
      double s = 0.0;
      for (int c = 0; c < 24; ++c) s += K[r * 24 + c] * u[c];
      worst = std::max(worst, std::abs(s) / kmax);
    }
  }
  std::printf("[hex stiffness] reference state: max |K u_rigid| / max |K| = %.1e\n", worst);
  CHECK(worst < 1e-12);
}

TEST_CASE("cable stiffness equals central differences of CableSet::add_forces",
          "[fe_static][stiffness]") {
  Nodes nodes;
  // Four cables of different laws/states share nothing: nodes 2e, 2e + 1.
  const double P[8][3] = {{0, 0, 0}, {3, 1, 0.5}, {1, 1, 1}, {2.5, -0.5, 1.8},
                          {0, 2, 0}, {0.5, 4, 1}, {2, 2, 2}, {4, 3, 1}};
  for (const auto& p : P) nodes.add(p[0], p[1], p[2]);
  calib::models::CableLaw<double> lin{250.0, 3.0};
  calib::models::CableLaw<double> pre{250.0, 3.0,
                                      40.0};  // preload: taut even in slight compression
  calib::models::CableLaw<double> tab{
      0.0, 3.0, 0.0, 0.0, {-0.1, 0.0, 0.05, 0.15, 0.3}, {-10.0, 0.0, 20.0, 35.0, 38.0}};
  CableSet cl("lin", lin, 1e-3), cp("pre", pre, 1e-3), ct("tab", tab, 1e-3);
  cl.add(nodes, 0, 1);
  cl.add(nodes, 2, 3);  // slack below
  cp.add(nodes, 4, 5);
  ct.add(nodes, 6, 7);
  ct.add(nodes, 0, 1);  // second tabulated cable, on another segment
  // Current state: cable 0 stretched 8 %, cable (2,3) shortened (slack), preloaded one
  // shortened 1 %, tabulated ones at strains in different segments, all rotated.
  const auto set_end = [&](Index a, Index b, double stretch, const std::array<double, 3>& tilt) {
    double d[3], L = 0.0;
    for (int i = 0; i < 3; ++i) {
      d[i] = nodes.X[i][b] - nodes.X[i][a] + tilt[i];
      L += d[i] * d[i];
    }
    L = std::sqrt(L);
    double L0 = 0.0;
    for (int i = 0; i < 3; ++i)
      L0 += (nodes.X[i][b] - nodes.X[i][a]) * (nodes.X[i][b] - nodes.X[i][a]);
    L0 = std::sqrt(L0);
    for (int i = 0; i < 3; ++i) nodes.x[i][b] = nodes.x[i][a] + d[i] * stretch * L0 / L;
  };
  set_end(0, 1, 1.08, {0.3, -0.2, 0.4});
  set_end(2, 3, 0.95, {0.1, 0.2, 0.0});
  set_end(4, 5, 0.99, {-0.3, 0.1, 0.2});
  set_end(6, 7, 1.20, {0.2, 0.2, -0.3});
  struct Probe {
    const CableSet* set;
    std::size_t e;
    const char* what;
    bool taut;
  };
  const Probe probes[] = {{&cl, 0, "linear, 8 %", true},
                          {&cl, 1, "linear, slack", false},
                          {&cp, 0, "preload, -1 %", true},
                          {&ct, 0, "curve, 20 %", true},
                          {&ct, 1, "curve, 8 %", true}};
  auto force = [&](const CableSet& s, std::size_t e) {
    CableSet one(s.name(), s.law(), 1e-3);
    one.add(nodes, s.node1(e), s.node2(e));
    for (auto& f : nodes.f) std::fill(f.begin(), f.end(), 0.0);
    EnergyIncrement de;
    one.add_forces(nodes, 0.0, 0.0, de);
    std::array<double, 6> g{};
    for (int i = 0; i < 3; ++i) {
      g[i] = -nodes.f[i][s.node1(e)];
      g[3 + i] = -nodes.f[i][s.node2(e)];
    }
    return g;
  };
  for (const Probe& p : probes) {
    const std::array<double, 9> Kb = p.set->stiffness_block(nodes, p.e);
    double Kfull[6][6];
    for (int I = 0; I < 2; ++I)
      for (int J = 0; J < 2; ++J)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            Kfull[3 * I + i][3 * J + j] = (I == J ? 1.0 : -1.0) * Kb[3 * i + j];
    const Index ends[2] = {p.set->node1(p.e), p.set->node2(p.e)};
    const double h = 1e-6;
    double err = 0.0, scale = 0.0, asym = 0.0;
    for (int J = 0; J < 2; ++J)
      for (int j = 0; j < 3; ++j) {
        const double x0 = nodes.x[j][ends[J]];
        nodes.x[j][ends[J]] = x0 + h;
        const auto gp = force(*p.set, p.e);
        nodes.x[j][ends[J]] = x0 - h;
        const auto gm = force(*p.set, p.e);
        nodes.x[j][ends[J]] = x0;
        for (int r = 0; r < 6; ++r) {
          const double fd = (gp[r] - gm[r]) / (2 * h);
          err += (Kfull[r][3 * J + j] - fd) * (Kfull[r][3 * J + j] - fd);
          scale += fd * fd;
        }
      }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) asym = std::max(asym, std::abs(Kb[3 * i + j] - Kb[3 * j + i]));
    double kn = 0.0;
    for (double v : Kb) kn += v * v;
    if (p.taut) {
      const double rel = std::sqrt(err / scale);
      std::printf("[cable stiffness] %-14s |K - K_fd|_F / |K_fd|_F = %.2e\n", p.what, rel);
      CHECK(rel <= 1e-6);
      CHECK(asym == 0.0);
    } else {
      std::printf("[cable stiffness] %-14s |K|_F = %.1e, |K_fd|_F = %.1e (slack)\n", p.what,
                  std::sqrt(kn), std::sqrt(scale));
      CHECK(kn == 0.0);
      CHECK(scale == 0.0);
    }
  }
}

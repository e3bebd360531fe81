// Element-level checks of the F-bar hex: patch test on a distorted mesh, forces = exact
// gradient of the stored energy (finite differences of the models/ energy), kernel = slow
// Eigen reference, lumped mass.
#include "calib/fe/hex8.hpp"
#include "calib/fe/mesh.hpp"
#include "fe_test_util.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace calib::fe;
using calib::models::Mat3;
using calib::models::MooneyRivlin027;
using calib::models::MooneyRivlinSplit;

namespace {

const RubberLaw kLaws[] = {MooneyRivlin027<double>{0.5, 4.2, 0.495},
                           MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495)};

// 3x3x3 block of 1 mm elements with every interior node moved by up to 0.25 mm.
struct DistortedBlock {
  Nodes nodes;
  Block blk;
  DistortedBlock() {
    blk = add_block(nodes, {.nx = 3, .ny = 3, .nz = 3, .lx = 3, .ly = 3, .lz = 3});
    distort(nodes, blk.interior_nodes(), 0.25, 7);
  }
};

void apply_linear(Nodes& nodes, const Mat3<double>& A, const std::array<double, 3>& c) {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (int d = 0; d < 3; ++d)
      nodes.x[d][i] =
          c[d] + A(d, 0) * nodes.X[0][i] + A(d, 1) * nodes.X[1][i] + A(d, 2) * nodes.X[2][i];
}

}  // namespace

TEST_CASE(
    "patch test: linear field on a distorted mesh gives constant stress and no interior force",
    "[hex][patch]") {
  for (const RubberLaw& law : kLaws) {
    DistortedBlock m;
    HexSet set("rubber", m.nodes, m.blk.hexes, law, 1.02e-3);
    Mat3<double> A;
    A << 1.30, 0.10, -0.05, 0.04, 0.85, 0.12, -0.08, 0.06, 0.92;  // finite stretch and shear
    apply_linear(m.nodes, A, {0.3, -0.2, 0.1});

    // Reference stress: the law itself (models/) at F = A.
    const Mat3<double> sigma = std::visit([&](const auto& l) { return l.cauchy(A); }, law);
    const double smax = sigma.cwiseAbs().maxCoeff();
    const auto st = set.element_cauchy(m.nodes);
    double err = 0.0;
    for (const auto& s : st)
      for (int k = 0; k < 6; ++k)
        err = std::max(err, std::abs(s[k] - sigma(calib::models::kVoigtPairs[k][0],
                                                  calib::models::kVoigtPairs[k][1])));
    INFO("law index " << law.index() << ", max |sigma| " << smax << " MPa, max stress error "
                      << err);
    CHECK(err < 1e-12 * smax);

    const auto f = test::kernel_forces(set, m.nodes);
    double fint = 0.0;
    for (Index n : m.blk.interior_nodes())
      for (int d = 0; d < 3; ++d) fint = std::max(fint, std::abs(f[d][n]));
    const double fmax = test::max_abs(f);
    INFO("max boundary force " << fmax << " N, max interior residual " << fint << " N");
    CHECK(fmax > 0.1);
    CHECK(fint < 1e-12 * fmax);

    // Total force on the model vanishes (the boundary forces balance).
    for (int d = 0; d < 3; ++d) {
      double sum = 0.0;
      for (double x : f[d]) sum += x;
      CHECK(std::abs(sum) < 1e-12 * fmax);
    }
  }
}

TEST_CASE("hex forces are the exact gradient of the stored energy (central differences)",
          "[hex][consistency]") {
  for (const RubberLaw& law : kLaws) {
    DistortedBlock m;
    HexSet set("rubber", m.nodes, m.blk.hexes, law, 1.02e-3);
    // Non-homogeneous finite deformation: random nodal motion of 0.15 mm on top of a stretch.
    std::mt19937 gen(3);
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      for (int d = 0; d < 3; ++d)
        m.nodes.x[d][i] =
            m.nodes.X[d][i] * (d == 0 ? 1.2 : 0.93) + 0.15 * (gen() / 4294967295.0 - 0.5) * 2;
    const auto f = test::kernel_forces(set, m.nodes);
    const double fmax = test::max_abs(f);
    double err = 0.0;
    const double h = 1e-6;
    for (std::size_t i = 0; i < m.nodes.size(); i += 5)
      for (int d = 0; d < 3; ++d) {
        const double x0 = m.nodes.x[d][i];
        m.nodes.x[d][i] = x0 + h;
        const double Wp = set.strain_energy(m.nodes);
        m.nodes.x[d][i] = x0 - h;
        const double Wm = set.strain_energy(m.nodes);
        m.nodes.x[d][i] = x0;
        err = std::max(err, std::abs((Wp - Wm) / (2 * h) - f[d][i]));
      }
    INFO("law " << law.index() << ": max force " << fmax << " N, max |FD - kernel| " << err
                << " N");
    CHECK(err < 1e-6 * fmax);

    // Kernel vs the slow Eigen reference implementation of the same element.
    std::array<std::vector<double>, 3> fr;
    for (auto& c : fr) c.assign(m.nodes.size(), 0.0);
    set.internal_forces(m.nodes, fr);
    double err2 = 0.0;
    for (int d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < m.nodes.size(); ++i)
        err2 = std::max(err2, std::abs(fr[d][i] - f[d][i]));
    INFO("max |reference - kernel| " << err2 << " N");
    CHECK(err2 < 1e-12 * fmax);
  }
}

TEST_CASE("strongly non-uniform element (theta/J outside [0.5, 2]) takes the exact cube-root path",
          "[hex][consistency]") {
  for (const RubberLaw& law : kLaws) {
    Nodes nodes;
    auto blk = add_block(nodes, {.nx = 1, .ny = 1, .nz = 1});
    HexSet set("one", nodes, blk.hexes, law, 1.0e-3);
    // Push node 7 (x = y = z = 1) 70 % of the way to node 1: J at its Gauss point collapses.
    for (int d = 0; d < 3; ++d) nodes.x[d][6] = 0.3 + 0.05 * d;
    const auto f = test::kernel_forces(set, nodes);
    const double fmax = test::max_abs(f);
    double err = 0.0;
    const double h = 1e-7;
    for (int i = 0; i < 8; ++i)
      for (int d = 0; d < 3; ++d) {
        const double x0 = nodes.x[d][i];
        nodes.x[d][i] = x0 + h;
        const double Wp = set.strain_energy(nodes);
        nodes.x[d][i] = x0 - h;
        const double Wm = set.strain_energy(nodes);
        nodes.x[d][i] = x0;
        err = std::max(err, std::abs((Wp - Wm) / (2 * h) - f[d][i]));
      }
    INFO("law " << law.index() << ": max force " << fmax << " N, max |FD - kernel| " << err
                << " N");
    CHECK(err < 1e-6 * fmax);
  }
}

TEST_CASE("lumped mass is rho V0 / 8 per node and sums to the model mass", "[hex]") {
  DistortedBlock m;
  HexSet set("rubber", m.nodes, m.blk.hexes, kLaws[0], 1.02e-3);
  std::vector<double> mass(m.nodes.size(), 0.0);
  set.add_mass(mass);
  double sum = 0.0;
  for (double x : mass) sum += x;
  CHECK(set.reference_volume() == Approx(27.0).epsilon(1e-13));
  CHECK(sum == Approx(1.02e-3 * 27.0).epsilon(1e-13));
}

TEST_CASE("hex_natural_coordinates inverts the trilinear map", "[hex][mesh]") {
  DistortedBlock m;
  const Hex& h = m.blk.hexes[13];  // the centre element, all nodes moved
  const std::array<double, 3> xi{0.3, -0.7, 0.55};
  const auto N = hex_shape_functions(xi);
  std::array<double, 3> p{0, 0, 0};
  for (int a = 0; a < 8; ++a)
    for (int d = 0; d < 3; ++d) p[d] += N[a] * m.nodes.X[d][h[a]];
  const auto back = hex_natural_coordinates(m.nodes, h, p);
  REQUIRE(back);
  for (int d = 0; d < 3; ++d) CHECK((*back)[d] == Approx(xi[d]).margin(1e-12));
}

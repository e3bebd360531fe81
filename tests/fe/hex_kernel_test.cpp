// The stages of the explicit hex kernel (calib/fe/hex8_kernel.hpp), each run alone on one batch
// of kTail lanes against closed forms: F of an affine motion, theta and alpha of a homogeneous
// state, the law's stress through the kernel, the nodal force's equilibrium and the volume
// gradient's Euler identity, and the stable step of a cube (docs/theory.md 4.5, 6.3).
#include "calib/fe/hex8_kernel.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace calib::fe;
using namespace calib::fe::hex8_detail;

namespace {

constexpr int NL = HexSet::kTail;
constexpr double kH = 2.0;  // cube edge (mm): X = xi, so J0 = I, w detJ0 = 1 per Gauss point

// Reference data of a batch of NL cubes [-1, 1]^3 in the layout of HexSet (hex8_kernel.hpp:
// per Gauss point 9 entries of J0^-1 then w detJ0, lane stride NB).
std::vector<double> cube_reference() {
  std::vector<double> ref(kRefPerBatch, 0.0);
  for (int q = 0; q < 8; ++q)
    for (int l = 0; l < NL; ++l) {
      double* r = &ref[q * kRefPerGp * NB];
      for (int k : {0, 4, 8}) r[k * NB + l] = 1.0;
      r[9 * NB + l] = 1.0;
    }
  return ref;
}

// Lane l: node positions x = F0 (X + shift), F0 a different shear-stretch per lane.
void affine_positions(Scratch<NL>& s, double F0[NL][9]) {
  for (int l = 0; l < NL; ++l) {
    const double g = 0.05 * l;
    const double F[9] = {1.1 + 0.02 * l, g, 0.0, 0.0, 0.95, 0.03, 0.01, 0.0, 0.9 - 0.01 * l};
    for (int k = 0; k < 9; ++k) F0[l][k] = F[k];
    for (int a = 0; a < 8; ++a) {
      const double X[3] = {double(kSign[a][0]) + 3.0, double(kSign[a][1]), double(kSign[a][2])};
      for (int i = 0; i < 3; ++i)
        s.x[a][i][l] = F[3 * i] * X[0] + F[3 * i + 1] * X[1] + F[3 * i + 2] * X[2];
    }
  }
}

}  // namespace

// An affine motion has F = F0 at every Gauss point exactly (trilinear interpolation is exact
// for it); round-off only, 1e-14.
TEST_CASE("kernel stage deformation_gradients: F, J and volume of an affine motion",
          "[fe][hex][kernel]") {
  const auto ref = cube_reference();
  Scratch<NL> s;
  double F0[NL][9];
  affine_positions(s, F0);
  deformation_gradients(s, ref.data());
  for (int l = 0; l < NL; ++l) {
    const double J0 = det3(F0[l]);
    for (int q = 0; q < 8; ++q) {
      for (int k = 0; k < 9; ++k) CHECK(std::abs(s.F[q][k][l] - F0[l][k]) < 1e-14);
      CHECK(s.J[q][l] == Approx(J0).epsilon(1e-14));
    }
    CHECK(s.theta[l] == Approx(8.0 * J0).epsilon(1e-14));  // current volume, V0 = 8
    CHECK(s.bad_J[l] == 0);
  }
}

// Homogeneous state: theta = J, alpha^2 = 1 (round-off of the series cube root, 1e-15) and the
// law's element constants (MAT_027: e0 = W3(theta^2); split: e0 = theta^-2/3, e1 = theta p).
TEST_CASE("kernel stage element_constants: theta, alpha and the law's constants",
          "[fe][hex][kernel]") {
  const auto ref = cube_reference();
  const double V0[NB] = {8, 8, 8, 8, 8, 8, 8, 8};
  const calib::models::MooneyRivlin027<double> mr{0.5, 4.2, 0.495};
  const auto sp = calib::models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
  Scratch<NL> s;
  double F0[NL][9];
  affine_positions(s, F0);
  deformation_gradients(s, ref.data());
  Scratch<NL> s2 = s;
  element_constants(s, calib::models::MooneyRivlin027<double>::Kernel(mr), V0);
  element_constants(s2, calib::models::MooneyRivlinSplit<double>::Kernel(sp), V0);
  for (int l = 0; l < NL; ++l) {
    const double J = det3(F0[l]);
    CHECK(s.theta[l] == Approx(J).epsilon(1e-14));
    for (int q = 0; q < 8; ++q) CHECK(std::abs(s.alpha2[q][l] - 1.0) < 1e-15);
    CHECK(s.e[0][l] == Approx(mr.W3(J * J)).epsilon(1e-13));
    CHECK(s2.e[0][l] == Approx(std::pow(J, -2.0 / 3.0)).epsilon(1e-15));
    CHECK(s2.e[1][l] == Approx(J * 2.0 * (J - 1.0) / sp.D1).epsilon(1e-14));
  }
}

// Homogeneous F: the nodal forces of the stress are f_a = v sigma grad N_a summed, so their sum
// over the nodes vanishes (equilibrium, round-off relative to max |f|: 1e-13), and the volume
// gradient satisfies Euler's identity sum_a x_a . dv/dx_a = 3 v (v is cubic in x; 1e-13). The
// Kirchhoff sum psum = sum_g w S : C_bar equals 8 tr(tau) of the law (1e-12).
TEST_CASE("kernel stages stress_pieces and nodal_pieces: equilibrium, Euler identity, pressure",
          "[fe][hex][kernel]") {
  const auto ref = cube_reference();
  const double V0[NB] = {8, 8, 8, 8, 8, 8, 8, 8};
  const auto y = calib::models::Yeoh<double>::from_nu(0.9, -0.05, 0.01, 0.495);
  const calib::models::Yeoh<double>::Kernel k(y);
  Scratch<NL> s;
  double F0[NL][9];
  affine_positions(s, F0);
  deformation_gradients(s, ref.data());
  element_constants(s, k, V0);
  stress_pieces(s, k, ref.data());
  nodal_pieces(s);
  for (int l = 0; l < NL; ++l) {
    double fmax = 0.0, sum[3] = {0, 0, 0}, euler = 0.0;
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) {
        fmax = std::max(fmax, std::abs(s.fa[a][i][l]));
        sum[i] += s.fa[a][i][l];
        euler += s.x[a][i][l] * s.fv[a][i][l];
      }
    for (double v : sum) CHECK(std::abs(v) < 1e-13 * fmax);
    const double vol = s.theta[l] * 8.0;
    CHECK(euler == Approx(3.0 * vol).epsilon(1e-13));
    calib::models::Mat3<double> F;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) F(i, j) = F0[l][3 * i + j];
    const double trtau = (F * y.pk2(F.transpose() * F) * F.transpose()).trace();
    CHECK(s.psum[l] == Approx(8.0 * trtau).epsilon(1e-12));
  }
}

// Cube of edge h at rest (no bulk viscosity): dt = L / c with c = sqrt((K + 4G/3) / rho) and
// L = h / sqrt(3) (element bound: v / sqrt(2 sum |dv/dx_a|^2), dv/dx_a = (h^2/4) signs) or
// L = h (LS-DYNA's V / A_max), docs/theory.md 6.3; p_bar = 0 at the reference state.
TEST_CASE("kernel stage pressure_and_step: the stable step of a cube", "[fe][hex][kernel]") {
  const auto ref = cube_reference();
  const double V0[NB] = {8, 8, 8, 8, 8, 8, 8, 8};
  const calib::models::MooneyRivlin027<double> mr{0.5, 4.2, 0.495};
  const calib::models::MooneyRivlin027<double>::Kernel k(mr);
  Scratch<NL> s;
  for (int l = 0; l < NL; ++l)
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) s.x[a][i][l] = kSign[a][i];
  deformation_gradients(s, ref.data());
  element_constants(s, k, V0);
  stress_pieces(s, k, ref.data());
  nodal_pieces(s);
  const double rho = 1.02e-3, M = k.K + 4.0 / 3.0 * k.G, c = std::sqrt(M / rho);
  for (bool lsdyna : {false, true}) {
    const StepInputs in{M, rho, 1.0 / rho, 1.5, 0.06, lsdyna, false};
    double dte[NL], bvp[NL], pm[NL];
    pressure_and_step(s, V0, in, dte, bvp, pm);
    for (int l = 0; l < NL; ++l) {
      CHECK(dte[l] == Approx((lsdyna ? kH : kH / std::sqrt(3.0)) / c).epsilon(1e-14));
      CHECK(bvp[l] == 0.0);
      CHECK(std::abs(pm[l]) < 1e-12);
    }
  }
}

// Plain-double symmetric 3x3 algebra in Voigt order for the element kernels of the rubber laws:
// the explicit hex kernel's S(C_bar) (calib/fe/hex8_kernel.hpp) and the static path's
// Kirchhoff stress and spatial tangent (calib/fe/hex8_stiffness.cpp). Written out element by
// element so that the compiler vectorises the explicit kernel across elements; the laws'
// Kernel and Tangent members (mooney_rivlin.hpp, yeoh.hpp) are built from these.
//
// Voigt order (11, 22, 33, 12, 23, 13) as tensor.hpp; tensor components throughout (no
// engineering factors). A 4th-order tensor with minor symmetries is a 6x6 array D[p][q] =
// c_ijkl, p = (ij), q = (kl).
//
// The functions are `static inline` (internal linkage in every file that includes this): GCC
// then inlines and contracts them as it does file-local helpers, which keeps the static path's
// floating-point results bit for bit what they are with the helpers local to one file.
#pragma once

namespace calib::models::voigt {

// kIndex[i][j] = Voigt position of (i, j); kPair[p] = (i, j) of position p.
constexpr int kIndex[3][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}};
constexpr int kPair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}};
constexpr double kOne[6] = {1, 1, 1, 0, 0, 0};  // I

using Tangent = double[6][6];

// adj(c) = det(c) c^-1 of a symmetric c.
static inline void adjugate_sym(const double c[6], double a[6]) {
  a[0] = c[1] * c[2] - c[4] * c[4];
  a[1] = c[0] * c[2] - c[5] * c[5];
  a[2] = c[0] * c[1] - c[3] * c[3];
  a[3] = c[5] * c[4] - c[3] * c[2];
  a[4] = c[3] * c[5] - c[0] * c[4];
  a[5] = c[3] * c[4] - c[5] * c[1];
}

// (a a)_ij for symmetric a.
static inline void sym_square(const double a[6], double out[6]) {
  for (int p = 0; p < 6; ++p) {
    const int i = kPair[p][0], j = kPair[p][1];
    out[p] = a[kIndex[i][0]] * a[kIndex[0][j]] + a[kIndex[i][1]] * a[kIndex[1][j]] +
             a[kIndex[i][2]] * a[kIndex[2][j]];
  }
}

static inline void set_zero(Tangent& D) {
  for (auto& row : D)
    for (double& v : row) v = 0.0;
}

// D += c A (x) B
static inline void add_outer(Tangent& D, double c, const double A[6], const double B[6]) {
  for (int p = 0; p < 6; ++p)
    for (int q = 0; q < 6; ++q) D[p][q] += c * A[p] * B[q];
}

// D += c A (.) A, (A (.) A)_ijkl = (A_ik A_jl + A_il A_jk) / 2
static inline void add_odot(Tangent& D, double c, const double A[6]) {
  for (int p = 0; p < 6; ++p) {
    const int i = kPair[p][0], j = kPair[p][1];
    for (int q = 0; q < 6; ++q) {
      const int k = kPair[q][0], l = kPair[q][1];
      D[p][q] += 0.5 * c * (A[kIndex[i][k]] * A[kIndex[j][l]] + A[kIndex[i][l]] * A[kIndex[j][k]]);
    }
  }
}

// X <- PP : X : PP with PP = II - (1/3) I (x) I (X minor-symmetric).
static inline void deviatoric_projection(Tangent& X) {
  double r[6] = {}, c[6] = {};
  for (int p = 0; p < 6; ++p)
    for (int n = 0; n < 3; ++n) {
      r[p] += X[n][p];  // (I : X)_q
      c[p] += X[p][n];  // (X : I)_p
    }
  const double t = r[0] + r[1] + r[2];
  for (int p = 0; p < 6; ++p)
    for (int q = 0; q < 6; ++q)
      X[p][q] += -kOne[p] * r[q] / 3.0 - c[p] * kOne[q] / 3.0 + t * kOne[p] * kOne[q] / 9.0;
}

// The volumetric/isochoric split in spatial form at F_bar with volume ratio theta, for any
// isochoric Kirchhoff stress tau~ and its tangent c~ (Holzapfel 2000, 6.6-6.7; docs/theory.md
// 1.5), with p = dU/dJ and pt = p + theta dp/dtheta of the volumetric energy U:
//   tau = theta p I + dev tau~
//   c   = theta [pt I (x) I - 2 p II] + PP : c~ : PP + (2/3) tr(tau~) PP
//         - (2/3) (I (x) dev tau~ + dev tau~ (x) I)
// On entry D holds c~, on exit c.
static inline void split_spatial(const double tt[6], double theta, double pr, double prt,
                                 double tau[6], Tangent& D) {
  double dt[6];
  const double trt = tt[0] + tt[1] + tt[2];
  for (int p = 0; p < 6; ++p) dt[p] = tt[p] - trt / 3.0 * kOne[p];
  for (int p = 0; p < 6; ++p) tau[p] = theta * pr * kOne[p] + dt[p];
  deviatoric_projection(D);
  // (2/3) tr(tau~) PP
  add_odot(D, 2.0 / 3.0 * trt, kOne);
  add_outer(D, -2.0 / 9.0 * trt, kOne, kOne);
  add_outer(D, -2.0 / 3.0, kOne, dt);
  add_outer(D, -2.0 / 3.0, dt, kOne);
  add_outer(D, theta * prt, kOne, kOne);
  add_odot(D, -2.0 * theta * pr, kOne);
}

}  // namespace calib::models::voigt

// The per-element stages of the Belytschko-Tsay shell kernel (docs/theory.md 5.1-5.5) that need
// no element history: the co-rotational frame, the element in it, the centre-point gradients,
// the deformation rates, the internal nodal forces of the resultants and the hourglass shape
// vector. ShellSet::add_forces (shell.cpp) runs them in this order per element, with the
// stress, hourglass and drilling updates that own history in between. They are always inlined
// into its element loop, so that it compiles to the one body it would be written as (the same
// floating-point contractions and vectorisation); they are in a header for the unit tests.
//
// Example (a flat unit square in z = 0, counter-clockwise seen from +z):
//   const double x[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
//   ShellFrame F;  make_frame(x, F);            // F.e = identity
//   double xl[4], yl[4], zl[4], vl[4][3], wl[4][3];   // v, w: nodal (angular) velocities
//   to_local(x, v, w, F, xl, yl, zl, vl, wl);         // xl = {-0.5, 0.5, 0.5, -0.5}
//   double A, B1[4], B2[4];
//   shape_gradients(xl, yl, A, B1, B2);               // A = 1, B1 = {-0.5, 0.5, 0.5, -0.5}
//   ShellRates r = shell_rates(B1, B2, vl, wl);       // r.dxx = dv_x/dx ...
#pragma once

#include <cmath>

namespace calib::fe {

// Hourglass base vector h of the 4-node quad (5.5, [FB81]).
inline constexpr double kShellHourglass[4] = {1.0, -1.0, 1.0, -1.0};

// Local frame of 5.1: e3 from the diagonals, e1 along side 1-2 projected, e2 = e3 x e1.
struct ShellFrame {
  double e[3][3];  // rows e1, e2, e3
};

// Returns false for a degenerate element (zero diagonal cross product or side 1-2 along e3).
[[gnu::always_inline]] inline bool make_frame(const double x[4][3], ShellFrame& F) {
  double r31[3], r42[3], r21[3];
  for (int d = 0; d < 3; ++d) {
    r31[d] = x[2][d] - x[0][d];
    r42[d] = x[3][d] - x[1][d];
    r21[d] = x[1][d] - x[0][d];
  }
  double n[3] = {r31[1] * r42[2] - r31[2] * r42[1], r31[2] * r42[0] - r31[0] * r42[2],
                 r31[0] * r42[1] - r31[1] * r42[0]};
  const double ln = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(ln > 0)) return false;
  for (double& c : n) c /= ln;
  const double p = r21[0] * n[0] + r21[1] * n[1] + r21[2] * n[2];
  double s[3] = {r21[0] - p * n[0], r21[1] - p * n[1], r21[2] - p * n[2]};
  const double ls = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  if (!(ls > 0)) return false;
  for (double& c : s) c /= ls;
  for (int d = 0; d < 3; ++d) {
    F.e[0][d] = s[d];
    F.e[2][d] = n[d];
  }
  F.e[1][0] = n[1] * s[2] - n[2] * s[1];
  F.e[1][1] = n[2] * s[0] - n[0] * s[2];
  F.e[1][2] = n[0] * s[1] - n[1] * s[0];
  return true;
}

// The element in its frame: nodal coordinates relative to the centroid (xl, yl, zl), velocities
// vl and angular velocities wl, all in local components. The stages take the element as these
// separate arrays, the caller's locals.
[[gnu::always_inline]] inline void to_local(const double x[4][3], const double v[4][3],
                                            const double w[4][3], const ShellFrame& F, double xl[4],
                                            double yl[4], double zl[4], double vl[4][3],
                                            double wl[4][3]) {
  const auto& R = F.e;
  double xc[3] = {0, 0, 0};
  for (int I = 0; I < 4; ++I)
    for (int d = 0; d < 3; ++d) xc[d] += 0.25 * x[I][d];
  for (int I = 0; I < 4; ++I) {
    const double r[3] = {x[I][0] - xc[0], x[I][1] - xc[1], x[I][2] - xc[2]};
    xl[I] = R[0][0] * r[0] + R[0][1] * r[1] + R[0][2] * r[2];
    yl[I] = R[1][0] * r[0] + R[1][1] * r[1] + R[1][2] * r[2];
    zl[I] = R[2][0] * r[0] + R[2][1] * r[1] + R[2][2] * r[2];
    for (int a = 0; a < 3; ++a)
      vl[I][a] = R[a][0] * v[I][0] + R[a][1] * v[I][1] + R[a][2] * v[I][2];
    for (int a = 0; a < 3; ++a)
      wl[I][a] = R[a][0] * w[I][0] + R[a][1] * w[I][1] + R[a][2] * w[I][2];
  }
}

// Area A and centre-point gradients B1I = dN_I/dx, B2I = dN_I/dy of the projected element
// (5.2). Returns false for a non-positive projected area (inverted or degenerate element).
[[gnu::always_inline]] inline bool shape_gradients(const double xl[4], const double yl[4],
                                                   double& A, double B1[4], double B2[4]) {
  const double A2 = (xl[2] - xl[0]) * (yl[3] - yl[1]) - (xl[3] - xl[1]) * (yl[2] - yl[0]);
  if (!(A2 > 0)) return false;
  const double inv2A = 1.0 / A2;
  A = 0.5 * A2;
  B1[0] = (yl[1] - yl[3]) * inv2A;
  B1[1] = (yl[2] - yl[0]) * inv2A;
  B1[2] = (yl[3] - yl[1]) * inv2A;
  B1[3] = (yl[0] - yl[2]) * inv2A;
  B2[0] = (xl[3] - xl[1]) * inv2A;
  B2[1] = (xl[0] - xl[2]) * inv2A;
  B2[2] = (xl[1] - xl[3]) * inv2A;
  B2[3] = (xl[2] - xl[0]) * inv2A;
  return true;
}

// Membrane rates, curvature rates (d(z) = d_m + z kappa) and transverse shear rates (5.2).
struct ShellRates {
  double dxx, dyy, gxy, kxx, kyy, kxy, gxz, gyz;
};

[[gnu::always_inline]] inline ShellRates shell_rates(const double B1[4], const double B2[4],
                                                     const double vl[4][3], const double wl[4][3]) {
  double dxx = 0, dyy = 0, gxy = 0, kxx = 0, kyy = 0, kxy = 0, gxz = 0, gyz = 0, swx = 0, swy = 0;
  for (int I = 0; I < 4; ++I) {
    dxx += B1[I] * vl[I][0];
    dyy += B2[I] * vl[I][1];
    gxy += B2[I] * vl[I][0] + B1[I] * vl[I][1];
    kxx += B1[I] * wl[I][1];
    kyy -= B2[I] * wl[I][0];
    kxy += B2[I] * wl[I][1] - B1[I] * wl[I][0];
    gxz += B1[I] * vl[I][2];
    gyz += B2[I] * vl[I][2];
    swx += wl[I][0];
    swy += wl[I][1];
  }
  gxz += 0.25 * swy;
  gyz -= 0.25 * swx;
  return {dxx, dyy, gxy, kxx, kyy, kxy, gxz, gyz};
}

// Internal nodal forces fl and moments ml (local frame) of the resultants N, M and the shear
// resultants (Qx, Qy): the transpose of the rate operator (5.4).
[[gnu::always_inline]] inline void resultant_forces(double A, const double B1[4],
                                                    const double B2[4], const double N[3],
                                                    const double M[3], double Qx, double Qy,
                                                    double fl[4][3], double ml[4][3]) {
  for (int I = 0; I < 4; ++I) {
    fl[I][0] = A * (B1[I] * N[0] + B2[I] * N[2]);
    fl[I][1] = A * (B2[I] * N[1] + B1[I] * N[2]);
    fl[I][2] = A * (B1[I] * Qx + B2[I] * Qy);
    ml[I][0] = A * (-B2[I] * M[1] - B1[I] * M[2] - 0.25 * Qy);
    ml[I][1] = A * (B1[I] * M[0] + B2[I] * M[2] + 0.25 * Qx);
    ml[I][2] = 0.0;
  }
}

// Hourglass shape vector gamma_I = (h_I - (h.x) B1_I - (h.y) B2_I) / 4 of the gamma projection
// [FB81 eq. 72] (5.5), orthogonal to the constant and the linear fields (gamma . 1 =
// gamma . x = gamma . y = 0), and BB = sum_I (B1I^2 + B2I^2) for the stiffness constants.
[[gnu::always_inline]] inline void hourglass_shape(const double xl[4], const double yl[4],
                                                   const double B1[4], const double B2[4],
                                                   double gam[4], double& BB) {
  const double* h = kShellHourglass;
  double hx = 0, hy = 0;
  BB = 0;
  for (int I = 0; I < 4; ++I) {
    hx += h[I] * xl[I];
    hy += h[I] * yl[I];
    BB += B1[I] * B1[I] + B2[I] * B2[I];
  }
  for (int I = 0; I < 4; ++I) gam[I] = 0.25 * (h[I] - hx * B1[I] - hy * B2[I]);
}

}  // namespace calib::fe

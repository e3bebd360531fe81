// The history-free stages of the Belytschko-Tsay kernel (calib/fe/shell_kernel.hpp,
// docs/theory.md 5.1-5.5) against closed forms and the invariants they must satisfy:
//   1. make_frame of a flat square tilted by 30 deg about x: e1 along side 1-2, e3 along the
//      diagonal cross product, e2 = e3 x e1 (closed form, 1e-15).
//   2. shape_gradients on a distorted quad: the centre-point B reproduces linear fields
//      (B1.x = B2.y = 1, B1.y = B2.x = 0, sum B = 0) and A is the shoelace area; the hourglass
//      vector gamma is orthogonal to 1, x and y, and is h / 4 for a square (5.5, [FB81]).
//   3. Frame, local element, gradients and rates together: a rigid motion (translation plus a
//      rotation about an arbitrary axis) of a tilted distorted quad has zero membrane, bending
//      and transverse shear rates; v = (a x, b y, 0), w = (0, k x, 0) give dxx = a, dyy = b,
//      kxx = k.
//   4. resultant_forces is the transpose of the rate operator: sum_I fl_I . vl_I + ml_I . wl_I =
//      A (N . d_m + M . kappa + Q . gamma) for arbitrary resultants and velocities (5.4).
// Tolerances: each identity holds in exact arithmetic; 1e-13 absolute covers round-off of sums
// of a few O(1) products.
#include "calib/fe/shell_kernel.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace calib::fe;

namespace {

constexpr double kTol = 1e-13;

// Nodes of a planar quad with in-plane coordinates (u, v) placed in the plane spanned by the
// orthonormal a, b through origin o.
void place(const double uv[4][2], const double o[3], const double a[3], const double b[3],
           double x[4][3]) {
  for (int I = 0; I < 4; ++I)
    for (int d = 0; d < 3; ++d) x[I][d] = o[d] + uv[I][0] * a[d] + uv[I][1] * b[d];
}

}  // namespace

TEST_CASE("make_frame of a tilted square: e1 along side 1-2, e3 normal, e2 = e3 x e1",
          "[shell][kernel]") {
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const double uv[4][2] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const double o[3] = {1, 2, 3}, a[3] = {1, 0, 0}, b[3] = {0, c, s};
  double x[4][3];
  place(uv, o, a, b, x);
  ShellFrame F;
  REQUIRE(make_frame(x, F));
  const double e1[3] = {1, 0, 0}, e2[3] = {0, c, s}, e3[3] = {0, -s, c};
  for (int d = 0; d < 3; ++d) {
    CHECK(F.e[0][d] == Approx(e1[d]).margin(1e-15));
    CHECK(F.e[1][d] == Approx(e2[d]).margin(1e-15));
    CHECK(F.e[2][d] == Approx(e3[d]).margin(1e-15));
  }
  const double collapsed[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  CHECK_FALSE(make_frame(collapsed, F));
}

TEST_CASE("centre-point gradients reproduce linear fields, gamma is orthogonal to them",
          "[shell][kernel]") {
  const double uv[4][2] = {{-1.1, -0.9}, {1.3, -1.0}, {0.8, 1.2}, {-0.9, 0.7}};
  double xl[4], yl[4], xc = 0, yc = 0;
  for (int I = 0; I < 4; ++I) xc += 0.25 * uv[I][0], yc += 0.25 * uv[I][1];
  for (int I = 0; I < 4; ++I) xl[I] = uv[I][0] - xc, yl[I] = uv[I][1] - yc;
  double A, B1[4], B2[4];
  REQUIRE(shape_gradients(xl, yl, A, B1, B2));
  double shoelace = 0;
  for (int I = 0; I < 4; ++I)
    shoelace += 0.5 * (uv[I][0] * uv[(I + 1) % 4][1] - uv[(I + 1) % 4][0] * uv[I][1]);
  CHECK(A == Approx(shoelace).epsilon(1e-14));
  double b1x = 0, b1y = 0, b2x = 0, b2y = 0, s1 = 0, s2 = 0;
  for (int I = 0; I < 4; ++I) {
    b1x += B1[I] * xl[I], b1y += B1[I] * yl[I];
    b2x += B2[I] * xl[I], b2y += B2[I] * yl[I];
    s1 += B1[I], s2 += B2[I];
  }
  CHECK(b1x == Approx(1.0).margin(kTol));
  CHECK(b2y == Approx(1.0).margin(kTol));
  CHECK(b1y == Approx(0.0).margin(kTol));
  CHECK(b2x == Approx(0.0).margin(kTol));
  CHECK(s1 == Approx(0.0).margin(kTol));
  CHECK(s2 == Approx(0.0).margin(kTol));

  double gam[4], BB;
  hourglass_shape(xl, yl, B1, B2, gam, BB);
  double g1 = 0, gx = 0, gy = 0, bb = 0;
  for (int I = 0; I < 4; ++I) {
    g1 += gam[I], gx += gam[I] * xl[I], gy += gam[I] * yl[I];
    bb += B1[I] * B1[I] + B2[I] * B2[I];
  }
  CHECK(g1 == Approx(0.0).margin(kTol));
  CHECK(gx == Approx(0.0).margin(kTol));
  CHECK(gy == Approx(0.0).margin(kTol));
  CHECK(BB == Approx(bb).epsilon(1e-15));

  const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  REQUIRE(shape_gradients(sx, sy, A, B1, B2));
  hourglass_shape(sx, sy, B1, B2, gam, BB);
  for (int I = 0; I < 4; ++I) CHECK(gam[I] == Approx(0.25 * kShellHourglass[I]).margin(kTol));
  CHECK(BB == Approx(0.5).margin(kTol));  // B1I, B2I = +-1/4 at each of the 4 nodes
}

TEST_CASE("rigid motion of a tilted distorted quad has zero deformation rates", "[shell][kernel]") {
  const double c = std::cos(0.4), s = std::sin(0.4);
  const double uv[4][2] = {{-1.1, -0.9}, {1.3, -1.0}, {0.8, 1.2}, {-0.9, 0.7}};
  const double o[3] = {0.5, -2.0, 1.0}, a[3] = {c, s, 0}, b[3] = {-s * c, c * c, s};
  double x[4][3], v[4][3], w[4][3];
  place(uv, o, a, b, x);
  const double v0[3] = {0.3, -1.2, 2.5}, om[3] = {0.7, -0.4, 1.1};
  for (int I = 0; I < 4; ++I) {
    const double r[3] = {x[I][0] - o[0], x[I][1] - o[1], x[I][2] - o[2]};
    v[I][0] = v0[0] + om[1] * r[2] - om[2] * r[1];
    v[I][1] = v0[1] + om[2] * r[0] - om[0] * r[2];
    v[I][2] = v0[2] + om[0] * r[1] - om[1] * r[0];
    for (int d = 0; d < 3; ++d) w[I][d] = om[d];
  }
  ShellFrame F;
  REQUIRE(make_frame(x, F));
  double xl[4], yl[4], zl[4], vl[4][3], wl[4][3];
  to_local(x, v, w, F, xl, yl, zl, vl, wl);
  double A, B1[4], B2[4];
  REQUIRE(shape_gradients(xl, yl, A, B1, B2));
  const ShellRates r = shell_rates(B1, B2, vl, wl);
  for (double rate : {r.dxx, r.dyy, r.gxy, r.kxx, r.kyy, r.kxy, r.gxz, r.gyz})
    CHECK(rate == Approx(0.0).margin(kTol));

  // Stretching and bending in the local frame: v = (a x, b y, 0), w = (0, k x, 0).
  const double ra = 0.02, rb = -0.01, rk = 0.003;
  for (int I = 0; I < 4; ++I) {
    vl[I][0] = ra * xl[I], vl[I][1] = rb * yl[I], vl[I][2] = 0.0;
    wl[I][0] = 0.0, wl[I][1] = rk * xl[I], wl[I][2] = 0.0;
  }
  const ShellRates q = shell_rates(B1, B2, vl, wl);
  CHECK(q.dxx == Approx(ra).margin(kTol));
  CHECK(q.dyy == Approx(rb).margin(kTol));
  CHECK(q.gxy == Approx(0.0).margin(kTol));
  CHECK(q.kxx == Approx(rk).margin(kTol));
  CHECK(q.kyy == Approx(0.0).margin(kTol));
}

TEST_CASE("resultant forces are the transpose of the rate operator (power identity)",
          "[shell][kernel]") {
  const double uv[4][2] = {{-1.1, -0.9}, {1.3, -1.0}, {0.8, 1.2}, {-0.9, 0.7}};
  double xl[4], yl[4], vl[4][3], wl[4][3];
  for (int I = 0; I < 4; ++I) {
    xl[I] = uv[I][0], yl[I] = uv[I][1];
    for (int a = 0; a < 3; ++a) {
      vl[I][a] = std::sin(1.0 + I + 3.0 * a);
      wl[I][a] = std::cos(2.0 + 0.5 * I + a);
    }
  }
  double A, B1[4], B2[4];
  REQUIRE(shape_gradients(xl, yl, A, B1, B2));
  const ShellRates r = shell_rates(B1, B2, vl, wl);
  const double N[3] = {1.5, -0.7, 0.4}, M[3] = {-0.3, 0.9, 0.25}, Qx = 0.6, Qy = -1.1;
  double fl[4][3], ml[4][3];
  resultant_forces(A, B1, B2, N, M, Qx, Qy, fl, ml);
  double nodal = 0.0;
  for (int I = 0; I < 4; ++I)
    for (int a = 0; a < 3; ++a) nodal += fl[I][a] * vl[I][a] + ml[I][a] * wl[I][a];
  const double resultant = A * (N[0] * r.dxx + N[1] * r.dyy + N[2] * r.gxy + M[0] * r.kxx +
                                M[1] * r.kyy + M[2] * r.kxy + Qx * r.gxz + Qy * r.gyz);
  CHECK(nodal == Approx(resultant).epsilon(1e-13));
  double sum[3] = {0, 0, 0};
  for (int I = 0; I < 4; ++I)
    for (int a = 0; a < 3; ++a) sum[a] += fl[I][a];
  for (double f : sum) CHECK(f == Approx(0.0).margin(kTol));  // no net force from stresses
}

// The stages of HexSet's explicit force kernel (hex8.cpp; docs/theory.md 4.5, 6.3, 6.4), one
// function each, so that each can be run and tested alone (tests/fe/hex_kernel_test.cpp).
// Internal to calib/fe.
//
// One batch of NL elements (lanes) in structure-of-arrays layout goes through
//   gather_positions / gather_velocities   nodal x (and v) of the batch's elements
//   deformation_gradients                  pass 0: F, J at the Gauss points, current volume
//   element_constants<Kernel>              theta = v / V0, the law's element constants,
//                                          alpha^2 = (theta/J)^(2/3) per Gauss point
//   stress_pieces<Kernel>                  pass 1: S(C_bar) by the law's kernel, the
//                                          Kirchhoff trace sum, G = w detJ0 P J0^-T summed
//                                          over the sum-factorisation pairs (gp_assemble)
//   stress_pieces_viscous<Kernel>          the same with the Prony terms' history update
//   nodal_pieces                           f_a (stress) and dv/dx_a at the nodes
//   pressure_and_step                      mean pressure, bulk viscosity, stable step
//   write_forces                           f = f_a + (p_bar - q) dv/dx into the set's buffer
// The law enters only through its Kernel (models/rubber_law.hpp contract): each stage is a
// template on it, so the hot loops are compiled per law with no call through a pointer.
//
// Every lane loop is innermost-vectorisable (GCC ivdep; `omp simd` made GCC 12 keep the local
// arrays as simd arrays and give up), with no branches inside except selects; the rare lane
// that needs an exact cube root outside [0.5, 2] is handled after the loop (OpenRadioss habit:
// the rare case goes through an index list, not a branch in the hot loop).
#pragma once

#include "calib/fe/hex8.hpp"
#include "calib/fe/hex8_gauss.hpp"
#include "models/kernel_algebra.hpp"

#include <cmath>
#include <cstring>

namespace calib::fe::hex8_detail {

constexpr int NB = HexSet::kBatch;
// Faces in LS-DYNA order (for the characteristic length L = V / A_max, docs/theory.md 6.3).
constexpr int kFace[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                             {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

// Sum factorisation (tensor-product structure of the trilinear hex at 2x2x2 Gauss points).
// With phi(s, p) = (1 + s p g) / 2 the 1-D shape value of node sign s at point sign p,
//   dN_a/dxi_j (q) = (s_j / 2) phi(s_A, p_A) phi(s_B, p_B)      ({A, B} = the other two axes),
// so dx/dxi_j at the 4 (p_A, p_B) point pairs is the bilinear interpolation of the 4 edge
// differences (x(s_j = +) - x(s_j = -)) / 2 — 20 operations per component instead of 64 — and,
// because phi is symmetric in (s, p), the force assembly sum_q G_q dN_a(q) is the same
// interpolation applied to G summed over p_j. Cuts the kernel from ~7.1 to ~4.9 kflop.
constexpr int kOther[3][2] = {{1, 2}, {0, 2}, {0, 1}};
struct SfTables {
  int node[3][2][4];  // [j][s_j (0 -, 1 +)][sA * 2 + sB] -> node a
  int pair[3][8];     // [j][gauss point q] -> pA * 2 + pB
};
constexpr SfTables make_sf() {
  SfTables t{};
  for (int j = 0; j < 3; ++j)
    for (int a = 0; a < 8; ++a) {
      const int sj = (kSign[a][j] + 1) / 2, sA = (kSign[a][kOther[j][0]] + 1) / 2,
                sB = (kSign[a][kOther[j][1]] + 1) / 2;
      t.node[j][sj][sA * 2 + sB] = a;
      t.pair[j][a] = sA * 2 + sB;  // Gauss points use the same sign table
    }
  return t;
}
constexpr SfTables kSf = make_sf();

// out[pA * 2 + pB] = sum_{sA, sB} phi(sA, pA) phi(sB, pB) v[sA * 2 + sB]; self-transpose.
inline void interp4(const double v[4], double out[4]) {
  constexpr double hg = 0.5 * kGauss;
  double y[4];  // [sA * 2 + pB]
  for (int sA = 0; sA < 2; ++sA) {
    const double m = 0.5 * (v[sA * 2] + v[sA * 2 + 1]), d = hg * (v[sA * 2 + 1] - v[sA * 2]);
    y[sA * 2] = m - d;
    y[sA * 2 + 1] = m + d;
  }
  for (int pB = 0; pB < 2; ++pB) {
    const double m = 0.5 * (y[pB] + y[2 + pB]), d = hg * (y[2 + pB] - y[pB]);
    out[pB] = m - d;
    out[2 + pB] = m + d;
  }
}

// r^(-1/3) without division or libm (vectorisable): z <- z (1-h)^(-1/3), h = 1 - r z^3, with
// the series of (1-h)^(-1/3) to h^4 (error ~ 0.11 h^5). Three passes from z = 1 are exact to
// round-off for r in [0.5, 2]; `ok` is false outside that, and the caller then uses std::cbrt.
inline double inv_cbrt(double r) {
  double z = 1.0;
#pragma GCC unroll 3
  for (int it = 0; it < 3; ++it) {
    const double h = 1.0 - r * z * z * z;
    z *= 1.0 + h * (1.0 / 3.0 + h * (2.0 / 9.0 + h * (14.0 / 81.0 + h * (35.0 / 243.0))));
  }
  return z;
}
inline bool inv_cbrt_exact(double r) { return r >= 0.5 && r <= 2.0; }

inline double det3(const double F[9]) {
  return F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
         F[2] * (F[3] * F[7] - F[4] * F[6]);
}

// Per-thread scratch of one batch of NL active lanes (about 50 kB for NL = kBatch = 32; lives on
// the stack). Lane strides of the set's own arrays (ref_, conn_, fe_) stay kBatch for any NL.
template <int NL> struct alignas(64) Scratch {
  double x[8][3][NL];
  double v[8][3][NL];
  double F[8][9][NL];
  double J[8][NL];
  double X[3][3][4][NL];   // dx_i/dxi_j at the Gauss pairs [j][i][pair]
  double HA[3][3][4][NL];  // sum over p_j of G_a [j][i][pair]
  double HV[3][3][4][NL];  // same for G_v
  double fa[8][3][NL];
  double fv[8][3][NL];
  double theta[NL], psum[NL], e[3][NL], alpha2[8][NL];
  unsigned char bad_J[NL];
};

// Reference data of one Gauss point: 9 entries of J0^-1 (row-major, dxi_i/dX_j), w detJ0.
constexpr int kRefPerGp = 10;
constexpr int kRefPerBatch = 8 * kRefPerGp * NB;

// Gather (the only indirect access): s.x[a][d][l] = x_d of node a of lane l.
template <int NL>
inline void gather_positions(Scratch<NL>& s, const Nodes& nodes, const Index* cn) {
  for (int a = 0; a < 8; ++a)
    for (int d = 0; d < 3; ++d) {
      const double* xd = nodes.x[d].data();
      for (int l = 0; l < NL; ++l) s.x[a][d][l] = xd[cn[a * NB + l]];
    }
}

template <int NL>
inline void gather_velocities(Scratch<NL>& s, const Nodes& nodes, const Index* cn) {
  for (int a = 0; a < 8; ++a)
    for (int d = 0; d < 3; ++d) {
      const double* vd = nodes.v[d].data();
      for (int l = 0; l < NL; ++l) s.v[a][d][l] = vd[cn[a * NB + l]];
    }
}

// Pass 0: F and J at the Gauss points (sum factorisation), s.theta = current volume for now,
// s.bad_J[l] set where some J <= 0 (or NaN). `ref`: the batch's reference data.
template <int NL> inline void deformation_gradients(Scratch<NL>& s, const double* ref) {
#pragma GCC ivdep
  for (int l = 0; l < NL; ++l) {
    s.psum[l] = 0.0;
    s.theta[l] = 0.0;
    s.bad_J[l] = 0;
  }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
#pragma GCC ivdep
      for (int l = 0; l < NL; ++l) {
        double e[4], o[4];
        for (int k = 0; k < 4; ++k)
          e[k] = 0.5 * (s.x[kSf.node[j][1][k]][i][l] - s.x[kSf.node[j][0][k]][i][l]);
        interp4(e, o);
        for (int k = 0; k < 4; ++k) s.X[j][i][k][l] = o[k];
      }
  for (int q = 0; q < 8; ++q) {
    const double* r = ref + q * kRefPerGp * NB;
    const int p0 = kSf.pair[0][q], p1 = kSf.pair[1][q], p2 = kSf.pair[2][q];
#pragma GCC ivdep
    for (int l = 0; l < NL; ++l) {
      double Jx[9];
      for (int i = 0; i < 3; ++i) {
        Jx[3 * i] = s.X[0][i][p0][l];
        Jx[3 * i + 1] = s.X[1][i][p1][l];
        Jx[3 * i + 2] = s.X[2][i][p2][l];
      }
      double F[9];
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
          F[3 * i + k] = Jx[3 * i] * r[k * NB + l] + Jx[3 * i + 1] * r[(3 + k) * NB + l] +
                         Jx[3 * i + 2] * r[(6 + k) * NB + l];
      for (int k = 0; k < 9; ++k) s.F[q][k][l] = F[k];
      const double J = det3(F);
      s.J[q][l] = J;
      s.theta[l] += r[9 * NB + l] * J;  // current volume for now
      s.bad_J[l] |= static_cast<unsigned char>(!(J > 0.0));
    }
  }
}

// Element constants: theta = v / V0, the law's constants (e), alpha^2 = (theta/J)^(2/3) per
// Gauss point; exact cube roots for the rare lanes outside inv_cbrt's range.
template <int NL, class Kernel>
inline void element_constants(Scratch<NL>& s, const Kernel& law, const double* V0) {
  bool any_bad_root = false;
#pragma GCC ivdep
  for (int l = 0; l < NL; ++l) {
    const double vol = s.theta[l];
    const double th = vol / V0[l];
    s.theta[l] = th;
    double e[3];
    law.element(th, e);
    if constexpr (Kernel::kNeedsThetaM23) {
      const double z = inv_cbrt(th);
      e[0] = z * z;
    }
    for (int k = 0; k < 3; ++k) s.e[k][l] = e[k];
  }
  for (int q = 0; q < 8; ++q)
#pragma GCC ivdep
    for (int l = 0; l < NL; ++l) {
      const double r = s.theta[l] / s.J[q][l];
      const double z = inv_cbrt(r);
      s.alpha2[q][l] = r * z;  // (theta/J)^(2/3)
    }
  for (int q = 0; q < 8; ++q)
    for (int l = 0; l < NL; ++l) any_bad_root |= !inv_cbrt_exact(s.theta[l] / s.J[q][l]);
  if (any_bad_root)  // rare: strongly non-uniform J inside one element
    for (int q = 0; q < 8; ++q)
      for (int l = 0; l < NL; ++l)
        if (!inv_cbrt_exact(s.theta[l] / s.J[q][l]) && s.J[q][l] > 0) {
          const double c = std::cbrt(s.theta[l] / s.J[q][l]);
          s.alpha2[q][l] = c * c;
        }
  if constexpr (Kernel::kNeedsThetaM23)
    for (int l = 0; l < NL; ++l)
      if (!(s.theta[l] >= 0.5 && s.theta[l] <= 2.0) && s.theta[l] > 0) {
        const double c = std::cbrt(s.theta[l]);
        s.e[0][l] = 1.0 / (c * c);
      }
}

// The Prony history of one batch (models/prony.hpp; docs/theory.md 1.9): per term i, Voigt
// component k, Gauss point q and lane l, h at [((i * 6 + k) * 8 + q) * NB + l]; the isochoric
// stress S_D, the right Cauchy-Green tensor C_bar and the non-equilibrium stress of the last
// committed evaluation at [(k * 8 + q) * NB + l]; the work of the non-equilibrium stress per lane.
// `commit` false (Lanczos probes, output): h is read, nothing written (a = 1, c = 0).
struct ViscoBatch {
  double* h;
  double* sd;
  double* cb;
  double* sq;
  double* work;
  int n;
  double g;  // sum of g_i
  double a[4], c1[4], c0[4];
  bool commit;
};

// C_bar = alpha^2 F^T F (Voigt) at Gauss point q of lane l, with F.
template <int NL>
[[gnu::always_inline]] inline void gp_right_cauchy_green(const Scratch<NL>& s, int q, int l,
                                                         double F[9], double c[6]) {
  for (int k = 0; k < 9; ++k) F[k] = s.F[q][k][l];
  const double al2 = s.alpha2[q][l];
  c[0] = al2 * (F[0] * F[0] + F[3] * F[3] + F[6] * F[6]);
  c[1] = al2 * (F[1] * F[1] + F[4] * F[4] + F[7] * F[7]);
  c[2] = al2 * (F[2] * F[2] + F[5] * F[5] + F[8] * F[8]);
  c[3] = al2 * (F[0] * F[1] + F[3] * F[4] + F[6] * F[7]);
  c[4] = al2 * (F[1] * F[2] + F[4] * F[5] + F[7] * F[8]);
  c[5] = al2 * (F[0] * F[2] + F[3] * F[5] + F[6] * F[8]);
}

// From the stress S at C_bar = c of Gauss point q, lane l: s.psum += w detJ0 S:C, and
// G = w detJ0 P J0^-T of the stress part (s.HA) and of the cofactor (s.HV), summed over p_j for
// the sum-factorised assembly.
template <int NL>
[[gnu::always_inline]] inline void gp_assemble(Scratch<NL>& s, int q, int l, const double* r,
                                               const int pr[3], const double F[9],
                                               const double c[6], const double S[6]) {
  const double J = s.J[q][l];
  const double al2 = s.alpha2[q][l];
  const double sc =
      S[0] * c[0] + S[1] * c[1] + S[2] * c[2] + 2.0 * (S[3] * c[3] + S[4] * c[4] + S[5] * c[5]);
  const double wd = r[9 * NB + l];
  s.psum[l] += wd * sc;
  // cofactor of F (= J F^-T)
  const double cf[9] = {
      F[4] * F[8] - F[5] * F[7], F[5] * F[6] - F[3] * F[8], F[3] * F[7] - F[4] * F[6],
      F[2] * F[7] - F[1] * F[8], F[0] * F[8] - F[2] * F[6], F[1] * F[6] - F[0] * F[7],
      F[1] * F[5] - F[2] * F[4], F[2] * F[3] - F[0] * F[5], F[0] * F[4] - F[1] * F[3]};
  const double Sm[9] = {S[0], S[3], S[5], S[3], S[1], S[4], S[5], S[4], S[2]};
  const double kc = sc / (3.0 * J);
  double Pa[9];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      Pa[3 * i + k] =
          al2 * (F[3 * i] * Sm[k] + F[3 * i + 1] * Sm[3 + k] + F[3 * i + 2] * Sm[6 + k]) -
          kc * cf[3 * i + k];
  // G = w detJ0 P J0^-T  (so that f_a,i = sum_j G_ij dN_a/dxi_j)
  double Ga[9], Gv[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double r0 = r[(3 * j) * NB + l], r1 = r[(3 * j + 1) * NB + l],
                   r2 = r[(3 * j + 2) * NB + l];
      Ga[3 * i + j] = wd * (Pa[3 * i] * r0 + Pa[3 * i + 1] * r1 + Pa[3 * i + 2] * r2);
      Gv[3 * i + j] = wd * (cf[3 * i] * r0 + cf[3 * i + 1] * r1 + cf[3 * i + 2] * r2);
    }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      s.HA[j][i][pr[j]][l] += Ga[3 * i + j];
      s.HV[j][i][pr[j]][l] += Gv[3 * i + j];
    }
}

// Pass 1: S_bar(C_bar) by the law's kernel at each Gauss point, then gp_assemble.
template <int NL, class Kernel>
inline void stress_pieces(Scratch<NL>& s, const Kernel& law, const double* ref) {
  std::memset(s.HA, 0, sizeof s.HA);
  std::memset(s.HV, 0, sizeof s.HV);
  for (int q = 0; q < 8; ++q) {
    const double* r = ref + q * kRefPerGp * NB;
    const int pr[3] = {kSf.pair[0][q], kSf.pair[1][q], kSf.pair[2][q]};
#pragma GCC ivdep
    for (int l = 0; l < NL; ++l) {
      double F[9], c[6];
      gp_right_cauchy_green(s, q, l, F, c);
      const double e[3] = {s.e[0][l], s.e[1][l], s.e[2][l]};
      double S[6];
      law.pk2(c, e, S);
      gp_assemble(s, q, l, r, pr, F, c, S);
    }
  }
}

// Pass 1 with the Prony terms: per Gauss point, in separate lane loops (each vectorises; a loop
// over the terms inside the lane loop would not),
//   1. S0 by the law's kernel and S_D = DEV S0 (C_bar^-1 = adj(C_bar) / theta^2, because
//      det C_bar = theta^2);
//   2. per term the exact step h(n+1) = a h(n) + c1 S_D(n+1) + c0 S_D(n), summed into H;
//   3. S = S0 - DEV H, the work w detJ0 (Q(n) + Q(n+1))/2 : (C(n+1) - C(n))/2 of the
//      non-equilibrium stress Q = S - S_inf = g S_D - DEV H (the Maxwell arms; S_inf = S0 - g S_D
//      the long-term stress), and gp_assemble.
template <int NL, class Kernel>
inline void stress_pieces_viscous(Scratch<NL>& s, const Kernel& law, const double* ref,
                                  const ViscoBatch& vb) {
  std::memset(s.HA, 0, sizeof s.HA);
  std::memset(s.HV, 0, sizeof s.HV);
  alignas(64) double S0[6][NL], sd[6][NL], H[6][NL], ad[6][NL], inv3[NL];
  for (int q = 0; q < 8; ++q) {
    const double* r = ref + q * kRefPerGp * NB;
    const int pr[3] = {kSf.pair[0][q], kSf.pair[1][q], kSf.pair[2][q]};
#pragma GCC ivdep
    for (int l = 0; l < NL; ++l) {
      double F[9], c[6], a6[6];
      gp_right_cauchy_green(s, q, l, F, c);
      const double e[3] = {s.e[0][l], s.e[1][l], s.e[2][l]};
      double S[6];
      law.pk2(c, e, S);
      models::voigt::adjugate_sym(c, a6);
      const double th = s.theta[l];
      const double i3 = 1.0 / (3.0 * th * th);
      const double s0c =
          S[0] * c[0] + S[1] * c[1] + S[2] * c[2] + 2.0 * (S[3] * c[3] + S[4] * c[4] + S[5] * c[5]);
      for (int k = 0; k < 6; ++k) {
        S0[k][l] = S[k];
        ad[k][l] = a6[k];
        sd[k][l] = S[k] - s0c * i3 * a6[k];
        H[k][l] = 0.0;
      }
      inv3[l] = i3;
    }
    for (int i = 0; i < vb.n; ++i)
      for (int k = 0; k < 6; ++k) {
        double* h = vb.h + ((i * 6 + k) * 8 + q) * NB;
        const double* sp = vb.sd + (k * 8 + q) * NB;
        const double a = vb.a[i], c1 = vb.c1[i], c0 = vb.c0[i];
        if (vb.commit) {
#pragma GCC ivdep
          for (int l = 0; l < NL; ++l) {
            const double hn = a * h[l] + c1 * sd[k][l] + c0 * sp[l];
            h[l] = hn;
            H[k][l] += hn;
          }
        } else {
#pragma GCC ivdep
          for (int l = 0; l < NL; ++l) H[k][l] += h[l];
        }
      }
#pragma GCC ivdep
    for (int l = 0; l < NL; ++l) {
      double F[9], c[6];
      gp_right_cauchy_green(s, q, l, F, c);
      const double hc = H[0][l] * c[0] + H[1][l] * c[1] + H[2][l] * c[2] +
                        2.0 * (H[3][l] * c[3] + H[4][l] * c[4] + H[5][l] * c[5]);
      double S[6], sv[6];
      for (int k = 0; k < 6; ++k) {
        sv[k] = -(H[k][l] - hc * inv3[l] * ad[k][l]);
        S[k] = S0[k][l] + sv[k];
      }
      if (vb.commit) {
        double w = 0.0;
        for (int k = 0; k < 6; ++k) {
          const int at = (k * 8 + q) * NB + l;
          const double f = k < 3 ? 0.25 : 0.5;  // shear components count twice in X : Y
          const double qk = vb.g * sd[k][l] + sv[k];
          w += f * (vb.sq[at] + qk) * (c[k] - vb.cb[at]);
          vb.sd[at] = sd[k][l];
          vb.cb[at] = c[k];
          vb.sq[at] = qk;
        }
        vb.work[l] += r[9 * NB + l] * w;
      }
      gp_assemble(s, q, l, r, pr, F, c, S);
    }
  }
}

// f_a,i = sum_j (s_j / 2) interp4(H_j,i)[sA(a), sB(a)]: the stress force s.fa and the volume
// gradient s.fv = dv/dx_a at the nodes.
template <int NL> inline void nodal_pieces(Scratch<NL>& s) {
  std::memset(s.fa, 0, sizeof s.fa);
  std::memset(s.fv, 0, sizeof s.fv);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
#pragma GCC ivdep
      for (int l = 0; l < NL; ++l) {
        double ha[4], hv[4], ta[4], tv[4];
        for (int k = 0; k < 4; ++k) {
          ha[k] = s.HA[j][i][k][l];
          hv[k] = s.HV[j][i][k][l];
        }
        interp4(ha, ta);
        interp4(hv, tv);
        for (int k = 0; k < 4; ++k) {
          s.fa[kSf.node[j][1][k]][i][l] += 0.5 * ta[k];
          s.fa[kSf.node[j][0][k]][i][l] -= 0.5 * ta[k];
          s.fv[kSf.node[j][1][k]][i][l] += 0.5 * tv[k];
          s.fv[kSf.node[j][0][k]][i][l] -= 0.5 * tv[k];
        }
      }
}

// What the step and pressure stage needs besides the batch: the dilatational modulus
// M = K + 4G/3 (small strain), the density, bulk viscosity, which length.
struct StepInputs {
  double M, rho0, inv_rho0, q1, q2;
  bool lsdyna, with_bv;
};

// Element pressure terms, bulk viscosity, stable step: dte[l] = dt_e, bvp[l] = q (-eps_kk) v,
// pm[l] = p_bar - q. Split in simple lane loops (one fused loop here defeated GCC 12's
// vectoriser).
template <int NL>
inline void pressure_and_step(const Scratch<NL>& s, const double* V0, const StepInputs& in,
                              double* dte, double* bvp, double pm[NL]) {
  double amax2[NL], bb[NL], dvdt[NL];
  for (int l = 0; l < NL; ++l) amax2[l] = bb[l] = dvdt[l] = 0.0;
  for (int f = 0; f < 6; ++f) {
    const int n0 = kFace[f][0], n1 = kFace[f][1], n2 = kFace[f][2], n3 = kFace[f][3];
#pragma GCC ivdep
    for (int l = 0; l < NL; ++l) {
      // quad area = |d1 x d2| / 2 with the diagonals d1, d2
      const double d1x = s.x[n2][0][l] - s.x[n0][0][l], d1y = s.x[n2][1][l] - s.x[n0][1][l],
                   d1z = s.x[n2][2][l] - s.x[n0][2][l];
      const double d2x = s.x[n3][0][l] - s.x[n1][0][l], d2y = s.x[n3][1][l] - s.x[n1][1][l],
                   d2z = s.x[n3][2][l] - s.x[n1][2][l];
      const double cx = d1y * d2z - d1z * d2y, cy = d1z * d2x - d1x * d2z,
                   cz = d1x * d2y - d1y * d2x;
      const double a2 = 0.25 * (cx * cx + cy * cy + cz * cz);
      amax2[l] = a2 > amax2[l] ? a2 : amax2[l];
    }
  }
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
#pragma GCC ivdep
      for (int l = 0; l < NL; ++l) bb[l] += s.fv[a][i][l] * s.fv[a][i][l];
  if (in.with_bv)
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
#pragma GCC ivdep
        for (int l = 0; l < NL; ++l) dvdt[l] += s.fv[a][i][l] * s.v[a][i][l];
  const double M = in.M, rho0 = in.rho0, inv_rho0 = in.inv_rho0, q1 = in.q1, q2 = in.q2;
  const bool lsdyna = in.lsdyna;
#pragma GCC ivdep
  for (int l = 0; l < NL; ++l) {
    const double th = s.theta[l];
    const double vol = th * V0[l];
    const double pbar = s.psum[l] / (3.0 * vol);
    const double Lq = vol / std::sqrt(amax2[l]);  // LS-DYNA length, also used in q (6.4)
    const double L = lsdyna ? Lq : vol / std::sqrt(2.0 * bb[l]);
    const double rho = rho0 / th;
    const double c = std::sqrt(M * th * inv_rho0);
    const double rate = dvdt[l] / vol;  // volumetric strain rate eps_kk = (dv/dt) / v
    const double comp = rate < 0.0 ? -rate : 0.0;
    const double qv = rho * Lq * (q1 * Lq * comp * comp + q2 * c * comp);
    const double Qs = (comp > 0.0 ? q2 * c : 0.0) + q1 * L * comp;
    dte[l] = L / (Qs + std::sqrt(Qs * Qs + c * c));
    bvp[l] = qv * comp * vol;
    pm[l] = pbar - qv;
  }
}

// f = f_a + (p_bar - q) dv/dx into the set's per-element buffer (lane stride NB).
template <int NL> inline void write_forces(const Scratch<NL>& s, const double pm[NL], double* fe) {
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
#pragma GCC ivdep
      for (int l = 0; l < NL; ++l) fe[(a * 3 + i) * NB + l] = s.fa[a][i][l] + pm[l] * s.fv[a][i][l];
}

}  // namespace calib::fe::hex8_detail

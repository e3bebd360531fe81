// Consistent tangent of the F-bar hex (see hex8_stiffness.hpp for the linearisation).
//
// Notation per Gauss point g: F (row-major, F_ij = dx_i/dX_j), J = det F, w = det J0 (Gauss
// weight 1), g_a = F^-T grad0 N_a (current spatial gradient of N_a), b = F_bar F_bar^T,
// tau = Kirchhoff stress of the law at F_bar, s = tr tau, D = Voigt matrix of the Kirchhoff
// spatial tangent c at F_bar (tensor components, D_pq = c_ijkl for p = (ij), q = (kl)).
// A nodal variation dx_ai (node a, direction i) gives h = e_i (x) g_a, whose symmetric part in
// engineering Voigt form eps_ai has three nonzeros (kEpsPos / kEpsComp below), tr h = g_a,i, and
// m_ai = (1/v) sum_g w J g_a,i (= dv/dx_ai / v, element-constant). With
//   sym h_bar = P eps + (m/3) 1,  P = I - (1/3) 1 1^T,  beta = (m - 1^T eps) / 3,
// the Gauss-point part of the second variation (hex8_stiffness.hpp) is the quadratic form of the
// 7-vector y = (eps, m) with the symmetric matrix
//   Q66 = P D P - (2/3)(tau 1^T + 1 tau^T) + (2s/9) 1 1^T
//   q6  = (1/3) P D 1 + (2/3) tau - (2s/9) 1
//   q77 = (1/9) 1^T D 1 + 2s/9,
// plus the terms that need the full (non-symmetric) h:
//   tau : (h2^T h1)  -> delta_ij g_a . tau g_b                     (geometric stiffness)
//   (s/3) tr(h1 h2)  -> (s/3) g_a,j g_b,i
//   p_bar d2v        -> p_bar w J (g_a,i g_b,j - g_a,j g_b,i)
// and the element rank-two term -p_bar v m_ai m_bj. The m-columns of Q are summed over the Gauss
// points first (u = sum_g w q6 . eps) and added as u m^T + m u^T + (sum_g w q77 - p_bar v) m m^T.
//
// Laws: the Kirchhoff stress tau and spatial tangent c at F_bar come from the law's Tangent
// (models/rubber_law.hpp contract; the forms are written out in mooney_rivlin.hpp, yeoh.hpp).
#include "calib/fe/hex8_stiffness.hpp"
#include "calib/fe/hex8_gauss.hpp"

#include <cmath>
#include <type_traits>
#include <variant>

namespace calib::fe {

namespace {

using hex8_detail::kGauss;
using hex8_detail::kSign;
using hex8_detail::ShapeTable;
constexpr const ShapeTable& kT = hex8_detail::kShapeTable;

// Voigt order (11, 22, 33, 12, 23, 13); kVoigt[i][j] = position of (i, j).
constexpr const auto& kVoigt = models::voigt::kIndex;
using models::voigt::kPair;
// Engineering-Voigt sym(e_i (x) g): value g[kEpsComp[i][k]] at position kEpsPos[i][k].
constexpr int kEpsPos[3][3] = {{0, 3, 5}, {1, 3, 4}, {2, 4, 5}};
constexpr int kEpsComp[3][3] = {{0, 1, 2}, {1, 0, 2}, {2, 1, 0}};
using models::voigt::kOne;  // I in Voigt (tensor components)
using Tan = models::voigt::Tangent;

inline double det3(const double F[9]) {
  return F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
         F[2] * (F[3] * F[7] - F[4] * F[6]);
}

template <class Law>
bool element_stiffness(const Law& law, const HexCoords& X, const HexCoords& x, double* K,
                       double* f) {
  double w[8], Jq[8], Fq[8][9], g[8][8][3];
  double vol = 0.0, V0 = 0.0;
  for (int q = 0; q < 8; ++q) {
    double J0[9] = {}, Jx[9] = {};
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          J0[3 * i + j] += X[a][i] * kT.dN[q][a][j];
          Jx[3 * i + j] += x[a][i] * kT.dN[q][a][j];
        }
    const double det0 = det3(J0);
    if (!(det0 > 0)) return false;
    // J0^-1 = adj / det, as HexSet's reference data (hex8.cpp), so F is the kernel's F.
    const double inv[9] = {
        (J0[4] * J0[8] - J0[5] * J0[7]) / det0, (J0[2] * J0[7] - J0[1] * J0[8]) / det0,
        (J0[1] * J0[5] - J0[2] * J0[4]) / det0, (J0[5] * J0[6] - J0[3] * J0[8]) / det0,
        (J0[0] * J0[8] - J0[2] * J0[6]) / det0, (J0[2] * J0[3] - J0[0] * J0[5]) / det0,
        (J0[3] * J0[7] - J0[4] * J0[6]) / det0, (J0[1] * J0[6] - J0[0] * J0[7]) / det0,
        (J0[0] * J0[4] - J0[1] * J0[3]) / det0};
    double* F = Fq[q];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        F[3 * i + k] = Jx[3 * i] * inv[k] + Jx[3 * i + 1] * inv[3 + k] + Jx[3 * i + 2] * inv[6 + k];
    const double J = det3(F);
    if (!(J > 0)) return false;
    // F^-T = cof(F) / J
    const double cf[9] = {
        F[4] * F[8] - F[5] * F[7], F[5] * F[6] - F[3] * F[8], F[3] * F[7] - F[4] * F[6],
        F[2] * F[7] - F[1] * F[8], F[0] * F[8] - F[2] * F[6], F[1] * F[6] - F[0] * F[7],
        F[1] * F[5] - F[2] * F[4], F[2] * F[3] - F[0] * F[5], F[0] * F[4] - F[1] * F[3]};
    for (int a = 0; a < 8; ++a) {
      double G0[3];  // grad0 N_a = J0^-T dN_a
      for (int j = 0; j < 3; ++j)
        G0[j] = inv[j] * kT.dN[q][a][0] + inv[3 + j] * kT.dN[q][a][1] + inv[6 + j] * kT.dN[q][a][2];
      for (int i = 0; i < 3; ++i)
        g[q][a][i] = (cf[3 * i] * G0[0] + cf[3 * i + 1] * G0[1] + cf[3 * i + 2] * G0[2]) / J;
    }
    w[q] = det0;
    Jq[q] = J;
    vol += det0 * J;
    V0 += det0;
  }
  const double theta = vol / V0;

  double tau[8][6], s[8], D[8][6][6];
  double psum = 0.0;
  for (int q = 0; q < 8; ++q) {
    const double c = std::cbrt(theta / Jq[q]);
    const double al2 = c * c;
    const double* F = Fq[q];
    double b[6];
    for (int p = 0; p < 6; ++p) {
      const int i = kPair[p][0], j = kPair[p][1];
      b[p] =
          al2 * (F[3 * i] * F[3 * j] + F[3 * i + 1] * F[3 * j + 1] + F[3 * i + 2] * F[3 * j + 2]);
    }
    law.eval(b, theta, tau[q], D[q]);
    s[q] = tau[q][0] + tau[q][1] + tau[q][2];
    psum += w[q] * s[q];
  }
  const double pbar = psum / (3.0 * vol);

  double m[24] = {};
  for (int q = 0; q < 8; ++q)
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) m[3 * a + i] += w[q] * Jq[q] * g[q][a][i] / vol;

  if (f) {
    for (int r = 0; r < 24; ++r) f[r] = 0.0;
    for (int q = 0; q < 8; ++q)
      for (int a = 0; a < 8; ++a)
        for (int i = 0; i < 3; ++i) {
          const double* ga = g[q][a];
          const double tg = tau[q][kVoigt[i][0]] * ga[0] + tau[q][kVoigt[i][1]] * ga[1] +
                            tau[q][kVoigt[i][2]] * ga[2];
          f[3 * a + i] += w[q] * (tg + (pbar * Jq[q] - s[q] / 3.0) * ga[i]);
        }
  }

  for (int r = 0; r < 24 * 24; ++r) K[r] = 0.0;
  double u[24] = {}, q77sum = 0.0;
  for (int q = 0; q < 8; ++q) {
    const Tan& Dq = D[q];
    const double* tq = tau[q];
    const double sq = s[q];
    double r1[6] = {}, c1[6] = {};  // 1^T D, D 1
    for (int p = 0; p < 6; ++p)
      for (int n = 0; n < 3; ++n) {
        r1[p] += Dq[n][p];
        c1[p] += Dq[p][n];
      }
    const double t = r1[0] + r1[1] + r1[2];
    double Q[6][6], q6[6];
    for (int p = 0; p < 6; ++p) {
      for (int k = 0; k < 6; ++k)
        Q[p][k] = Dq[p][k] - kOne[p] * r1[k] / 3.0 - c1[p] * kOne[k] / 3.0 +
                  t * kOne[p] * kOne[k] / 9.0 - 2.0 / 3.0 * (tq[p] * kOne[k] + kOne[p] * tq[k]) +
                  2.0 * sq / 9.0 * kOne[p] * kOne[k];
      q6[p] = (c1[p] - kOne[p] * t / 3.0) / 3.0 + 2.0 / 3.0 * tq[p] - 2.0 * sq / 9.0 * kOne[p];
    }
    const double q77 = t / 9.0 + 2.0 * sq / 9.0;
    // Q eps_bj and q6 . eps_bj for every column DOF; tau g_b.
    double QB[24][6], qm[24], tg[8][3];
    for (int bn = 0; bn < 8; ++bn) {
      const double* gb = g[q][bn];
      for (int j = 0; j < 3; ++j) {
        const int c = 3 * bn + j;
        const int p0 = kEpsPos[j][0], p1 = kEpsPos[j][1], p2 = kEpsPos[j][2];
        const double v0 = gb[kEpsComp[j][0]], v1 = gb[kEpsComp[j][1]], v2 = gb[kEpsComp[j][2]];
        for (int p = 0; p < 6; ++p) QB[c][p] = Q[p][p0] * v0 + Q[p][p1] * v1 + Q[p][p2] * v2;
        qm[c] = q6[p0] * v0 + q6[p1] * v1 + q6[p2] * v2;
        tg[bn][j] = tq[kVoigt[j][0]] * gb[0] + tq[kVoigt[j][1]] * gb[1] + tq[kVoigt[j][2]] * gb[2];
      }
    }
    const double wq = w[q];
    const double cA = wq * (sq / 3.0 - pbar * Jq[q]), cB = wq * pbar * Jq[q];
    for (int an = 0; an < 8; ++an) {
      const double* ga = g[q][an];
      for (int i = 0; i < 3; ++i) {
        double* Kr = K + (3 * an + i) * 24;
        const int p0 = kEpsPos[i][0], p1 = kEpsPos[i][1], p2 = kEpsPos[i][2];
        const double v0 = wq * ga[kEpsComp[i][0]], v1 = wq * ga[kEpsComp[i][1]],
                     v2 = wq * ga[kEpsComp[i][2]];
        for (int bn = 0; bn < 8; ++bn) {
          const double* gb = g[q][bn];
          const double geo = wq * (ga[0] * tg[bn][0] + ga[1] * tg[bn][1] + ga[2] * tg[bn][2]);
          for (int j = 0; j < 3; ++j) {
            const int c = 3 * bn + j;
            Kr[c] += v0 * QB[c][p0] + v1 * QB[c][p1] + v2 * QB[c][p2] + (i == j ? geo : 0.0) +
                     cA * ga[j] * gb[i] + cB * ga[i] * gb[j];
          }
        }
      }
    }
    for (int r = 0; r < 24; ++r) u[r] += wq * qm[r];
    q77sum += wq * q77;
  }
  const double cm = q77sum - pbar * vol;
  for (int r = 0; r < 24; ++r)
    for (int c = 0; c < 24; ++c) K[r * 24 + c] += u[r] * m[c] + m[r] * u[c] + cm * m[r] * m[c];
  return true;
}

// The one dispatch from a law to its static-path form (models/rubber_law.hpp contract).
template <class Fn> decltype(auto) with_law(const RubberLaw& law, Fn&& fn) {
  return std::visit(
      [&](const auto& mlaw) {
        using Law = std::decay_t<decltype(mlaw)>;
        return fn(typename Law::Tangent(mlaw));
      },
      law);
}

}  // namespace

bool hex_element_stiffness(const RubberLaw& law, const HexCoords& X, const HexCoords& x,
                           HexMatrix& K, HexVector* f) {
  return with_law(law, [&](const auto& lk) {
    return element_stiffness(lk, X, x, K.data(), f ? f->data() : nullptr);
  });
}

bool for_each_hex_stiffness(const HexSet& set, const Nodes& nodes,
                            const std::function<void(std::size_t, const HexMatrix&)>& sink,
                            std::size_t* bad_element) {
  return with_law(set.law(), [&](const auto& lk) {
    HexCoords X, x;
    HexMatrix K;
    const auto& conn = set.connectivity();
    for (std::size_t e = 0; e < conn.size(); ++e) {
      for (int a = 0; a < 8; ++a)
        for (int i = 0; i < 3; ++i) {
          X[a][i] = nodes.X[i][conn[e][a]];
          x[a][i] = nodes.x[i][conn[e][a]];
        }
      if (!element_stiffness(lk, X, x, K.data(), nullptr)) {
        if (bad_element) *bad_element = e;
        return false;
      }
      sink(e, K);
    }
    return true;
  });
}

}  // namespace calib::fe

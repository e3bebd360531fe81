// LS-DYNA *MAT_PIECEWISE_LINEAR_PLASTICITY (MAT_024): small-strain J2 (von Mises) plasticity
// with isotropic hardening, the plate material of [KM07] (docs/theory.md 5.7).
//
//   PiecewiseLinearJ2 law(paper_plate_material());        // E, nu + Table 2 hardening
//   PiecewiseLinearJ2 bl(72e3, 0.33, BilinearHardening{276.0, 1000.0});   // SIGY, ETAN form
//
//   // 3-D, hypo-elastic increment (the caller rotates stress into the current frame):
//   J2State s{Vec6<double>::Zero(), 0.0};
//   J2Result3D r = law.update_3d(s, deps);       // deps: Voigt (11,22,33,12,23,13), eng. shears
//   s = r.state();                                // r.tangent = consistent 6x6 tangent
//
//   // Plane stress (sigma33 = 0), one call per Belytschko-Tsay through-thickness point:
//   PlaneStressState p{Vec3<double>::Zero(), 0.0};
//   PlaneStressResult q = law.update_plane_stress(p, deps_inplane);  // (e11, e22, gamma12)
//   p = q.state();  thickness strain increment q.deps33, consistent 3x3 tangent q.tangent.
//
// Hardening: sigma_y(eps_p) interpolated linearly in the (plastic strain, stress) table; beyond
// the last point the last segment is extrapolated (LS-DYNA behaviour, docs/theory.md 5.7 (M)).
// Below the first point (eps_p < 0 never occurs) the first segment would be used. At a kink the
// hardening modulus is the slope of the segment to the right (the one plastic flow enters).
// A one-point table is perfectly plastic. The bilinear alternative (no table: SIGY + ETAN)
// has Eh = E ETAN / (E - ETAN) and is stored as the equivalent two-point table, so both go
// through the same code.
//
// Return maps (backward Euler, closest-point projection):
//   update_3d            radial return, Simo & Hughes, Computational Inelasticity (1998)
//                        [SH98] ch. 3 (J2 flow theory, radial return and its consistent
//                        elastoplastic moduli), with a general (tabulated) hardening law.
//   update_plane_stress  Simo & Taylor, CMAME 1986 / [SH98] ch. 3 (plane-stress return),
//                        exactly as restated in docs/theory.md 5.7: Newton on the squared
//                        consistency function f(dgamma) in the eigenbasis of P.
// Both scalar equations are solved by a bracketed (safeguarded) Newton iteration: the tabulated
// sigma_y has kinks, where plain Newton may overshoot; a bracket [lo, hi] with f(lo) > 0 > f(hi)
// is kept and a bisection step replaces any Newton step that leaves it or stalls.
//
// Hardening must be non-decreasing (H >= 0): then both consistency functions are strictly
// monotone in the multiplier, the solution is unique and the tangents below are well defined
// (softening would make the local problem non-unique and the plate mesh dependent; [KM07]
// Table 2 does not need it). The constructor rejects softening tables.
//
// The per-point calls allocate nothing (fixed-size Eigen types; the table is read in place).
#pragma once

#include "models/material_set.hpp"
#include "models/tensor.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace calib::models {

// State carried per 3-D material point.
struct J2State {
  Vec6<double> stress = Vec6<double>::Zero();  // Cauchy, Voigt (11,22,33,12,23,13), MPa
  double eps_p = 0.0;                          // effective (equivalent) plastic strain
};

struct J2Result3D {
  Vec6<double> stress = Vec6<double>::Zero();
  double eps_p = 0.0;
  Mat6<double> tangent = Mat6<double>::Zero();  // d stress_{n+1} / d deps (eng. shears), MPa;
                                                // zero when not requested
  double delta_eps_p = 0.0;                     // effective plastic strain increment of this step
  int iterations = 0;  // Newton (or bisection) iterations; 0 for an elastic step
  bool plastic = false;
  J2State state() const { return {stress, eps_p}; }
};

// State carried per plane-stress point (per shell integration point): in-plane stress only,
// sigma33 = 0 by construction; transverse shears are elastic and handled by the shell (5.3).
struct PlaneStressState {
  Vec3<double> stress = Vec3<double>::Zero();  // (sigma11, sigma22, sigma12), MPa
  double eps_p = 0.0;
};

struct PlaneStressResult {
  Vec3<double> stress = Vec3<double>::Zero();
  double eps_p = 0.0;
  double deps33 = 0.0;                          // thickness strain increment, elastic + plastic
  Mat3<double> tangent = Mat3<double>::Zero();  // d stress_{n+1} / d (de11, de22, dgamma12),
                                                // MPa; zero when not requested
  double delta_eps_p = 0.0;
  double dgamma = 0.0;  // plastic multiplier of [SH98] / docs/theory.md 5.7, 1/MPa
  int iterations = 0;
  bool plastic = false;
  PlaneStressState state() const { return {stress, eps_p}; }
};

// The bilinear MAT_024 input (no curve): initial yield SIGY and tangent modulus ETAN of the
// stress - total strain curve in uniaxial tension.
struct BilinearHardening {
  double sigy = 0.0;  // MPa
  double etan = 0.0;  // MPa, 0 <= ETAN < E
};

// Von Mises equivalent stress, 3-D Voigt (tensor shear components).
inline double von_mises(const Vec6<double>& s) {
  const double p = (s[0] + s[1] + s[2]) / 3.0;
  const double d0 = s[0] - p, d1 = s[1] - p, d2 = s[2] - p;
  return std::sqrt(1.5 *
                   (d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])));
}

// Von Mises equivalent stress under plane stress (sigma33 = sigma13 = sigma23 = 0).
inline double von_mises_plane_stress(const Vec3<double>& s) {
  return std::sqrt(std::max(0.0, s[0] * s[0] - s[0] * s[1] + s[1] * s[1] + 3.0 * s[2] * s[2]));
}

class PiecewiseLinearJ2 {
 public:
  // MAT_024 with a tabulated curve (LCSS or the EPS/ES pairs): E, nu and mat.hardening.
  explicit PiecewiseLinearJ2(const J2Material& mat)
      : PiecewiseLinearJ2(mat.E, mat.nu, mat.hardening.plastic_strain, mat.hardening.stress) {}

  // MAT_024 without a curve: bilinear, Eh = E ETAN / (E - ETAN) ([LSK *MAT_024], 5.7).
  PiecewiseLinearJ2(double E, double nu, const BilinearHardening& b)
      : PiecewiseLinearJ2(E, nu, {0.0, 1.0},
                          {b.sigy, b.sigy + bilinear_hardening_modulus(E, b.etan)}) {}

  // Eh = E ETAN / (E - ETAN): the plastic modulus that gives slope ETAN on sigma vs total strain.
  static double bilinear_hardening_modulus(double E, double etan) {
    if (!(etan >= 0.0 && etan < E)) throw std::invalid_argument("MAT_024: need 0 <= ETAN < E");
    return E * etan / (E - etan);
  }

  double youngs_modulus() const { return E_; }
  double poisson_ratio() const { return nu_; }
  double shear_modulus() const { return G_; }
  double bulk_modulus() const { return K_; }
  const std::vector<double>& table_plastic_strain() const { return ep_; }
  const std::vector<double>& table_stress() const { return sy_; }

  // sigma_y(eps_p): linear interpolation, last segment extrapolated.
  double yield_stress(double eps_p) const {
    if (ep_.size() == 1) return sy_[0];
    const std::size_t i = segment(eps_p);
    return sy_[i] + slope_[i] * (eps_p - ep_[i]);
  }

  // H = d sigma_y / d eps_p, right-hand slope at a kink; 0 for a one-point table.
  double hardening_modulus(double eps_p) const {
    return ep_.size() == 1 ? 0.0 : slope_[segment(eps_p)];
  }

  // Both at once (one table search): returns sigma_y(eps_p), sets H.
  double yield_stress(double eps_p, double& H) const {
    if (ep_.size() == 1) {
      H = 0.0;
      return sy_[0];
    }
    const std::size_t i = segment(eps_p);
    H = slope_[i];
    return sy_[i] + slope_[i] * (eps_p - ep_[i]);
  }

  // Index i of the segment [ep_i, ep_{i+1}) holding eps_p, clamped to the first / last segment.
  std::size_t segment(double eps_p) const {
    if (ep_.size() < 2) return 0;
    const auto it = std::upper_bound(ep_.begin() + 1, ep_.end() - 1, eps_p);
    return static_cast<std::size_t>(it - ep_.begin()) - 1;
  }

  // Isotropic elasticity, Voigt with engineering shear strains.
  Mat6<double> elastic_3d() const {
    Mat6<double> C = Mat6<double>::Zero();
    C.topLeftCorner<3, 3>().setConstant(lambda_);
    for (int i = 0; i < 3; ++i) C(i, i) += 2.0 * G_;
    for (int i = 3; i < 6; ++i) C(i, i) = G_;
    return C;
  }

  // Plane-stress elasticity (sigma33 = 0) on (e11, e22, gamma12).
  Mat3<double> elastic_plane_stress() const {
    const double c = E_ / (1.0 - nu_ * nu_);
    Mat3<double> C;
    C << c, c * nu_, 0.0, c * nu_, c, 0.0, 0.0, 0.0, G_;
    return C;
  }

  // 3-D radial return [SH98] ch. 3. Trial sigma_tr = sigma_n + C deps; if
  // q_tr = sqrt(3/2) |s_tr| > sigma_y(eps_p,n) solve for the plastic strain increment dp
  //     r(dp) = q_tr - 3 G dp - sigma_y(eps_p,n + dp) = 0,
  // then s = (1 - 3 G dp / q_tr) s_tr (flow along n = s_tr/|s_tr|, which backward Euler keeps).
  // Consistent tangent ([SH98] ch. 3 consistent moduli, written for a general hardening slope):
  //   D = K 1(x)1 + 2G (1 - 3G dp/q_tr) I_dev + 6G^2 (dp/q_tr - 1/(3G + H)) n(x)n,
  // H = hardening modulus at eps_p,n+1 (right slope; the map is only one-sided differentiable
  // where eps_p,n+1 sits exactly on a table kink).
  J2Result3D update_3d(const J2State& st, const Vec6<double>& deps,
                       bool want_tangent = true) const {
    J2Result3D r;
    const Vec6<double> trial = st.stress + elastic_3d_times(deps);
    const double p = (trial[0] + trial[1] + trial[2]) / 3.0;
    Vec6<double> s = trial;
    for (int i = 0; i < 3; ++i) s[i] -= p;
    const double q_tr = von_mises(trial);
    const double sy_n = yield_stress(st.eps_p);

    if (q_tr - sy_n <= 0.0) {
      r.stress = trial;
      r.eps_p = st.eps_p;
      if (want_tangent) r.tangent = elastic_3d();
      return r;
    }

    // r(dp) is strictly decreasing for H >= 0; sigma_y(eps_n + dp) >= sy_n gives r(hi) <= 0.
    const double three_g = 3.0 * G_;
    auto residual = [&](double dp, double& dr) {
      double H = 0.0;
      const double sy = yield_stress(st.eps_p + dp, H);
      dr = -three_g - H;
      return q_tr - three_g * dp - sy;
    };
    const double hi = (q_tr - sy_n) / three_g;
    const auto sol = bracketed_newton(residual, q_tr - sy_n, hi, kTolRel * sy_n);
    const double dp = sol.x;

    const double scale = 1.0 - three_g * dp / q_tr;
    r.stress = s * scale;
    for (int i = 0; i < 3; ++i) r.stress[i] += p;
    r.eps_p = st.eps_p + dp;
    r.delta_eps_p = dp;
    r.iterations = sol.iterations;
    r.plastic = true;

    if (want_tangent) {
      // n = s_tr / |s_tr| in tensor components; |s_tr| = sqrt(2/3) q_tr.
      const Vec6<double> n = s / (std::sqrt(2.0 / 3.0) * q_tr);
      const double H = hardening_modulus(r.eps_p);
      Mat6<double> Idev = Mat6<double>::Zero();
      Idev.topLeftCorner<3, 3>().setConstant(-1.0 / 3.0);
      for (int i = 0; i < 3; ++i) Idev(i, i) += 1.0;
      for (int i = 3; i < 6; ++i) Idev(i, i) = 0.5;  // column acts on engineering shear
      Mat6<double> D = 2.0 * G_ * scale * Idev;
      D.topLeftCorner<3, 3>().array() += K_;
      D += 6.0 * G_ * G_ * (dp / q_tr - 1.0 / (three_g + H)) * (n * n.transpose());
      r.tangent = D;
    }
    return r;
  }

  // Plane-stress return (Simo & Taylor 1986; [SH98] ch. 3; docs/theory.md 5.7).
  // With P = 1/3 [[2,-1,0],[-1,2,0],[0,0,6]] (so sigma^T P sigma = 2/3 q^2) and Cps the
  // plane-stress moduli, backward Euler gives sigma = Xi sigma_tr, Xi = (I + dgamma Cps P)^-1,
  // diagonal in the common eigenbasis of Cps and P:
  //   mode (1,1,0)/sqrt2: factor 1/(1 + dgamma E/(3(1-nu)))     mode (1,-1,0)/sqrt2, (0,0,1):
  //   factor 1/(1 + 2 G dgamma).
  // Consistency, solved for dgamma:
  //   f(dgamma) = xi/2 - sigma_y^2(eps_p,n + dgamma sqrt(2/3 xi)) / 3 = 0,  xi = sigma^T P sigma,
  // with xi(dgamma) = A/(1 + a1 dgamma)^2 + B/(1 + a2 dgamma)^2,
  //   A = (s11+s22)_tr^2 / 6,  B = (s22-s11)_tr^2 / 2 + 2 s12_tr^2,  a1 = E/(3(1-nu)), a2 = 2G.
  // Thickness strain: de33 = -nu/(1-nu) (de11 + de22)_elastic - (dep11 + dep22), the plastic
  // in-plane strains being dgamma P sigma_{n+1} (docs/theory.md 5.7).
  // Consistent tangent: linearisation of these same discrete equations (same structure as the
  // [SH98] plane-stress consistent moduli; derivation: dsigma = Xm (deps - d(dgamma) n), and
  // the linearised consistency condition gives d(dgamma)):
  //   D = Xm - c (Xm n)(Xm n)^T / (c n^T Xm n + h),   Xm = (Cps^-1 + dgamma P)^-1, n = P sigma,
  //   theta = sqrt(2/3 xi), c = 1 - 4/9 sigma_y H dgamma / theta, h = 2/3 sigma_y H theta;
  // c n^T Xm n + h = -f'(dgamma) > 0, so the division is always safe (c may be negative for
  // very large steps with steep hardening; the formula is exact either way).
  PlaneStressResult update_plane_stress(const PlaneStressState& st, const Vec3<double>& deps,
                                        bool want_tangent = true) const {
    PlaneStressResult r;
    const double c0 = E_ / (1.0 - nu_ * nu_);
    const Vec3<double> trial{st.stress[0] + c0 * (deps[0] + nu_ * deps[1]),
                             st.stress[1] + c0 * (nu_ * deps[0] + deps[1]),
                             st.stress[2] + G_ * deps[2]};
    const double sy_n = yield_stress(st.eps_p);
    const double sum_tr = trial[0] + trial[1];
    const double dif_tr = trial[1] - trial[0];
    const double A = sum_tr * sum_tr / 6.0;
    const double B = 0.5 * dif_tr * dif_tr + 2.0 * trial[2] * trial[2];
    const double f_tr = 0.5 * (A + B) - sy_n * sy_n / 3.0;

    if (f_tr <= 0.0) {
      r.stress = trial;
      r.eps_p = st.eps_p;
      r.deps33 = -nu_ / (1.0 - nu_) * (deps[0] + deps[1]);
      if (want_tangent) r.tangent = elastic_plane_stress();
      return r;
    }

    const double a1 = E_ / (3.0 * (1.0 - nu_));
    const double a2 = 2.0 * G_;
    auto xi_of = [&](double dg, double& dxi) {
      const double d1 = 1.0 + a1 * dg, d2 = 1.0 + a2 * dg;
      dxi = -2.0 * a1 * A / (d1 * d1 * d1) - 2.0 * a2 * B / (d2 * d2 * d2);
      return A / (d1 * d1) + B / (d2 * d2);
    };
    auto residual = [&](double dg, double& df) {
      double dxi = 0.0;
      const double xi = xi_of(dg, dxi);
      const double theta = std::sqrt(2.0 / 3.0 * xi);
      const double ep = st.eps_p + dg * theta;
      double H = 0.0;
      const double R = yield_stress(ep, H);
      df = 0.5 * dxi - 2.0 / 3.0 * R * H * (theta + dg * dxi / (3.0 * theta));
      return 0.5 * xi - R * R / 3.0;
    };
    // Upper bracket: xi <= (A + B)/(1 + min(a1,a2) dg)^2, and sigma_y >= sy_n (H >= 0), so at
    // the dg where that bound equals 2/3 sy_n^2 we have f <= 0.
    const double hi = (std::sqrt((A + B) / (2.0 / 3.0 * sy_n * sy_n)) - 1.0) / std::min(a1, a2);
    const auto sol = bracketed_newton(residual, f_tr, hi, kTolRel * (2.0 / 3.0) * sy_n * sy_n);
    const double dg = sol.x;

    const double d1 = 1.0 + a1 * dg, d2 = 1.0 + a2 * dg;
    const double sum = sum_tr / d1, dif = dif_tr / d2;
    r.stress = Vec3<double>{0.5 * (sum - dif), 0.5 * (sum + dif), trial[2] / d2};
    double dxi = 0.0;
    const double xi = xi_of(dg, dxi);
    const double theta = std::sqrt(2.0 / 3.0 * xi);
    r.delta_eps_p = dg * theta;
    r.eps_p = st.eps_p + r.delta_eps_p;
    r.dgamma = dg;
    r.iterations = sol.iterations;
    r.plastic = true;
    // dep11 + dep22 = dgamma (sigma11 + sigma22)/3 (rows 1-2 of P sigma).
    const double dep_sum = dg * sum / 3.0;
    r.deps33 = -nu_ / (1.0 - nu_) * (deps[0] + deps[1] - dep_sum) - dep_sum;

    if (want_tangent) {
      // Xm = (Cps^-1 + dgamma P)^-1 = Q diag(lambda_k / (1 + dgamma lambda_k p_k)) Q^T.
      const double m1 = E_ / (1.0 - nu_) / d1;  // on (1,1,0)/sqrt2
      const double m2 = E_ / (1.0 + nu_) / d2;  // on (1,-1,0)/sqrt2
      Mat3<double> Xm;
      Xm << 0.5 * (m1 + m2), 0.5 * (m1 - m2), 0.0, 0.5 * (m1 - m2), 0.5 * (m1 + m2), 0.0, 0.0, 0.0,
          G_ / d2;
      const Vec3<double>& s = r.stress;
      const Vec3<double> n{(2.0 * s[0] - s[1]) / 3.0, (2.0 * s[1] - s[0]) / 3.0, 2.0 * s[2]};
      const Vec3<double> Xn = Xm * n;
      double H = 0.0;
      const double R = yield_stress(r.eps_p, H);
      const double c = 1.0 - 4.0 / 9.0 * R * H * dg / theta;
      const double h = 2.0 / 3.0 * R * H * theta;
      r.tangent = Xm - (c / (c * n.dot(Xn) + h)) * (Xn * Xn.transpose());
    }
    return r;
  }

 private:
  // Relative tolerance of the scalar consistency equations: a few hundred ulps of the yield
  // stress, well below the 1e-10 the tests ask of the yield-surface residual.
  static constexpr double kTolRel = 1e-13;
  static constexpr int kMaxIter = 100;

  PiecewiseLinearJ2(double E, double nu, std::vector<double> ep, std::vector<double> sy)
      : E_(E), nu_(nu), ep_(std::move(ep)), sy_(std::move(sy)) {
    if (!(E_ > 0.0) || !(nu_ > -1.0 && nu_ < 0.5))
      throw std::invalid_argument("MAT_024: need E > 0, -1 < nu < 0.5");
    if (ep_.empty() || ep_.size() != sy_.size())
      throw std::invalid_argument("MAT_024: hardening table needs matching, non-empty columns");
    if (ep_[0] != 0.0)
      throw std::invalid_argument("MAT_024: hardening table must start at eps_p = 0");
    if (!(sy_[0] > 0.0)) throw std::invalid_argument("MAT_024: initial yield stress must be > 0");
    for (std::size_t i = 0; i + 1 < ep_.size(); ++i) {
      if (!(ep_[i + 1] > ep_[i]))
        throw std::invalid_argument("MAT_024: plastic strains must increase strictly");
      const double H = (sy_[i + 1] - sy_[i]) / (ep_[i + 1] - ep_[i]);
      if (!(H >= 0.0))
        throw std::invalid_argument("MAT_024: softening segment " + std::to_string(i) +
                                    " not supported (H < 0)");
      slope_.push_back(H);
    }
    G_ = E_ / (2.0 * (1.0 + nu_));
    K_ = E_ / (3.0 * (1.0 - 2.0 * nu_));
    lambda_ = K_ - 2.0 / 3.0 * G_;
  }

  Vec6<double> elastic_3d_times(const Vec6<double>& e) const {
    const double le = lambda_ * (e[0] + e[1] + e[2]);
    return Vec6<double>{le + 2.0 * G_ * e[0],
                        le + 2.0 * G_ * e[1],
                        le + 2.0 * G_ * e[2],
                        G_ * e[3],
                        G_ * e[4],
                        G_ * e[5]};
  }

  struct Root {
    double x;
    int iterations;
  };

  // Root of a strictly decreasing g on [0, hi] with g(0) = g0 > 0 >= g(hi) (rtsafe-style
  // safeguarded Newton: Newton steps that leave the bracket, or that fail to halve |g|, are
  // replaced by bisection). fn(x, dg) returns g(x) and sets dg = g'(x) (right derivative).
  template <class Fn> static Root bracketed_newton(Fn& fn, double g0, double hi, double tol) {
    double lo = 0.0, x = 0.0, g = g0, dg = 0.0;
    fn(0.0, dg);
    bool bisect = false;
    int it = 0;
    for (; it < kMaxIter; ++it) {
      double xn = bisect ? 0.5 * (lo + hi) : x - g / dg;
      if (!(xn >= lo && xn <= hi)) xn = 0.5 * (lo + hi);
      double dgn = 0.0;
      const double gn = fn(xn, dgn);
      bisect = std::abs(gn) > 0.5 * std::abs(g);
      if (gn > 0.0)
        lo = xn;
      else
        hi = xn;
      x = xn;
      g = gn;
      dg = dgn;
      if (std::abs(g) <= tol || hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * hi)
        return {x, it + 1};
    }
    return {x, it};  // not reached for H >= 0 (bisection alone halves the bracket each step)
  }

  double E_, nu_;
  std::vector<double> ep_, sy_, slope_;  // table and its segment slopes (hardening moduli)
  double G_ = 0.0, K_ = 0.0, lambda_ = 0.0;
};

}  // namespace calib::models

// Drucker stability of incompressible hyperelastic constants (docs/theory.md section 2).
//
// Drucker: d tau : d eps > 0 for every increment of logarithmic strain. With incompressibility
// (eps3 = -eps1 - eps2) and the pressure eliminated this is positive definiteness of the 2x2
// matrix D = d(tau_i - tau_3)/d eps_j, i,j = 1,2 (docs/theory.md 2.1). Since
// tau_i - tau_3 = dW^/d eps_i for W^(eps1, eps2) = W(e^eps1, e^eps2, e^(-eps1-eps2)), D is the
// Hessian of W^ and hence symmetric; stable <=> tr D > 0 and det D > 0.
//
// What is here:
//   mooney_rivlin_trace_det       closed forms of 2.2 for W = C10(I1bar-3) + C01(I2bar-3)
//   drucker_matrix                generic check of 2.4 for any deviatoric energy W(l1,l2,l3)
//                                 (Jet gradient + central difference of the gradient)
//   drucker_mooney_rivlin         Abaqus-style report: six checks (uniaxial/equibiaxial/planar x
//                                 tension/compression) over nominal strain [-0.9, 9] in steps of
//                                 0.01, first unstable point refined by bisection; plus the
//                                 paper's weaker dP/dlambda > 0 criterion ([KM07] section 4, 2.3)
//   drucker_report                the same report for any deviatoric energy (generic check)
//   stable_cone_angles            the cone of (C10, C01) that is stable over the window
//
// Example:
//   auto r = calib::models::drucker_mooney_rivlin(-0.3, 6.9);
//   // r.stable == false; equibiaxial tension first unstable at nominal strain 1.18993
#pragma once

#include "models/homogeneous.hpp"
#include "models/tensor.hpp"

#include <ceres/jet.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

namespace calib::models {

// Symmetric 2x2 Drucker matrix in the log-strain coordinates (eps1, eps2), eps3 eliminated.
struct DruckerMatrix {
  double d11 = 0.0, d12 = 0.0, d22 = 0.0;
  double trace() const { return d11 + d22; }
  double det() const { return d11 * d22 - d12 * d12; }
  bool stable() const { return trace() > 0.0 && det() > 0.0; }
};

struct DruckerCheck {
  Mode mode;
  bool tension;
  std::optional<double>
      first_unstable_strain;  // nominal strain lambda - 1; none = stable in window
};

struct DruckerReport {
  bool stable = true;                // all six checks stable in the window
  std::vector<DruckerCheck> checks;  // order: uniaxial T, C, equibiaxial T, C, planar T, C
  // [KM07] criterion dP/dlambda > 0 on the uniaxial nominal curve (2.3), reported separately:
  // it is weaker than Drucker and must not be used as the fit constraint.
  std::optional<double> paper_criterion_first_unstable_strain_tension;
  std::optional<double> paper_criterion_first_unstable_strain_compression;
};

// Scan settings (docs/theory.md 2.1: Abaqus checks stretch 0.1 ... 10 in nominal-strain steps
// of 0.01, (M)). tol is the bisection width used to refine each first unstable point.
struct DruckerWindow {
  double strain_min = -0.9;
  double strain_max = 9.0;
  double step = 0.01;
  double tol = 1e-6;
};

// Principal stretches (l1, l2, l3) of the incompressible paths (docs/theory.md 1.4 / 2.1).
inline Vec3<double> path_stretches(Mode m, double lambda) {
  switch (m) {
    case Mode::uniaxial: return {lambda, 1.0 / std::sqrt(lambda), 1.0 / std::sqrt(lambda)};
    case Mode::equibiaxial: return {lambda, lambda, 1.0 / (lambda * lambda)};
    case Mode::planar: return {lambda, 1.0, 1.0 / lambda};
  }
  return {1.0, 1.0, 1.0};
}

// Closed forms of docs/theory.md 2.2 (derived there with sympy) for the two-term MR: they give
// trace and determinant of D (which is all the test needs), not its entries.
struct TraceDet {
  double trace, det;
  bool stable() const { return trace > 0.0 && det > 0.0; }
};

inline TraceDet mooney_rivlin_trace_det(Mode m, double c10, double c01, double l) {
  const double l2 = l * l, l3 = l2 * l, l4 = l2 * l2, l6 = l4 * l2, l8 = l4 * l4;
  switch (m) {
    case Mode::uniaxial:
      return {4.0 / l2 * (c10 * (l4 + 3.0 * l) + c01 * (3.0 * l3 + 1.0)),
              16.0 / l3 * (c10 + c01 * l2) * (c10 * (2.0 * l4 + l) + c01 * (l3 + 2.0))};
    case Mode::equibiaxial:
      return {8.0 / l4 * (l6 + 1.0) * (c10 + c01 * l2),
              16.0 / l6 * (c10 * l4 + c01) * (c10 * (l6 + 2.0) + c01 * (2.0 * l8 + l2))};
    case Mode::planar:
      return {4.0 / l2 * (c10 * (l4 + l2 + 2.0) + c01 * (2.0 * l4 + l2 + 1.0)),
              16.0 / l4 *
                  ((c10 * c10 + c01 * c01) * (l6 + l4 + l2) +
                   c10 * c01 * (l8 + 2.0 * l6 + 2.0 * l2 + 1.0))};
  }
  return {0.0, 0.0};
}

// Generic route (docs/theory.md 2.4) for any deviatoric energy W(l1, l2, l3) callable with
// ceres::Jet<double, 2> arguments (write constants as plain doubles or T(x)). The gradient
// tau_i - tau_3 = dW^/d eps_i is exact (Jet); D is its central difference in eps with
// h = 1e-5: truncation ~h^2 |W^''''| and round-off ~1e-16/h, both ~1e-10 relative, far below
// what the sign tests and the 1e-6 strain bisection need.
template <class Energy> DruckerMatrix drucker_matrix(const Energy& W, Mode m, double lambda) {
  using J2 = ceres::Jet<double, 2>;
  const Vec3<double> l = path_stretches(m, lambda);
  const double e1 = std::log(l[0]), e2 = std::log(l[1]);
  auto grad = [&](double a, double b) {
    const J2 x(a, 0), y(b, 1);
    const J2 w = W(exp(x), exp(y), exp(-x - y));
    return std::pair<double, double>{w.v[0], w.v[1]};
  };
  const double h = 1e-5;
  const auto gp1 = grad(e1 + h, e2), gm1 = grad(e1 - h, e2);
  const auto gp2 = grad(e1, e2 + h), gm2 = grad(e1, e2 - h);
  DruckerMatrix D;
  D.d11 = (gp1.first - gm1.first) / (2.0 * h);
  D.d22 = (gp2.second - gm2.second) / (2.0 * h);
  // Symmetrise the two mixed differences (equal up to truncation) to halve their error.
  D.d12 = 0.5 * ((gp2.first - gm2.first) + (gp1.second - gm1.second)) / (2.0 * h);
  return D;
}

// First nominal strain in [0, strain_max] (tension) or [strain_min, 0] (compression) at which
// stable_at(lambda) is false, scanning the grid 0, +-step, ... (endpoint included) and refining
// the first failure by bisection against the last stable grid point to a bracket <= tol;
// returns the unstable end of that bracket (so the returned point is itself unstable).
// Instability confined between two grid points is not seen, exactly as in Abaqus's check.
template <class Pred>
std::optional<double> first_unstable_strain(const Pred& stable_at, bool tension,
                                            const DruckerWindow& w) {
  const double end = tension ? w.strain_max : w.strain_min;
  const double sign = tension ? 1.0 : -1.0;
  if (sign * end < 0.0) return std::nullopt;
  const int n = static_cast<int>(std::ceil(std::abs(end) / w.step - 1e-9));
  double prev = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double e = (k == n) ? end : sign * w.step * k;
    if (!stable_at(1.0 + e)) {
      if (k == 0) return 0.0;
      double good = prev, bad = e;
      while (std::abs(bad - good) > w.tol) {
        const double mid = 0.5 * (good + bad);
        (stable_at(1.0 + mid) ? good : bad) = mid;
      }
      return bad;
    }
    prev = e;
  }
  return std::nullopt;
}

namespace detail {
template <class Pred>
DruckerReport drucker_scan(const Pred& stable_at_mode, const DruckerWindow& w) {
  DruckerReport r;
  for (Mode m : {Mode::uniaxial, Mode::equibiaxial, Mode::planar}) {
    for (bool tension : {true, false}) {
      auto pred = [&](double lambda) { return stable_at_mode(m, lambda); };
      DruckerCheck c{m, tension, first_unstable_strain(pred, tension, w)};
      if (c.first_unstable_strain) r.stable = false;
      r.checks.push_back(c);
    }
  }
  return r;
}
}  // namespace detail

// [KM07] section 4 criterion (docs/theory.md 2.3): dP/dlambda > 0 on the uniaxial nominal curve,
//   dP/dlambda = 2 C10 (1 + 2 l^-3) + 6 C01 l^-4 > 0  <=>  C10 (l^4 + 2 l) + 3 C01 > 0.
inline bool paper_criterion_stable(double c10, double c01, double l) {
  return c10 * (l * l * l * l + 2.0 * l) + 3.0 * c01 > 0.0;
}

// Abaqus-style report for the two-term MR from the closed forms of 2.2, plus the paper criterion.
inline DruckerReport drucker_mooney_rivlin(double c10, double c01, const DruckerWindow& w) {
  DruckerReport r = detail::drucker_scan(
      [&](Mode m, double l) { return mooney_rivlin_trace_det(m, c10, c01, l).stable(); }, w);
  auto paper = [&](double l) { return paper_criterion_stable(c10, c01, l); };
  r.paper_criterion_first_unstable_strain_tension = first_unstable_strain(paper, true, w);
  r.paper_criterion_first_unstable_strain_compression = first_unstable_strain(paper, false, w);
  return r;
}
inline DruckerReport drucker_mooney_rivlin(double c10, double c01, double strain_min = -0.9,
                                           double strain_max = 9.0) {
  DruckerWindow w;
  w.strain_min = strain_min;
  w.strain_max = strain_max;
  return drucker_mooney_rivlin(c10, c01, w);
}

// The same six checks for any deviatoric energy by the generic route (no paper criterion:
// that one is defined on the MR nominal curve only).
template <class Energy> DruckerReport drucker_report(const Energy& W, const DruckerWindow& w = {}) {
  return detail::drucker_scan([&](Mode m, double l) { return drucker_matrix(W, m, l).stable(); },
                              w);
}

// Two-term MR deviatoric energy for the generic route, W = C10 (I1 - 3) + C01 (I2 - 3) on
// isochoric stretches (docs/theory.md 2.2); a cross-check of the closed forms.
struct MooneyRivlinDeviatoric {
  double c10, c01;
  template <class T> T operator()(const T& l1, const T& l2, const T& l3) const {
    const T a = l1 * l1, b = l2 * l2, c = l3 * l3;
    return c10 * (a + b + c - 3.0) + c01 * (a * b + b * c + c * a - 3.0);
  }
};

// Stable cone of (C10, C01) over the window. D is linear in (C10, C01), so the stable set at one
// stretch is {c : c10 D1 + c01 D2 > 0} (an LMI), and over the window an intersection of LMIs:
// a convex cone in the plane, described by its two boundary angles theta_lo < theta_hi
// (c = r (cos theta, sin theta), r > 0). It contains the closed positive quadrant minus the
// origin (2.2: C10, C01 >= 0, C10 + C01 > 0 is stable), so theta_hi is found by bisection on
// [pi/2, pi] (C10 = -1, C01 = 0 is unstable) and theta_lo on [-pi/2, 0]; the boundary rays are
// the marginally stable directions (to ~tol_rad; bisection keeps the stable end).
struct StableCone {
  double theta_lo, theta_hi;  // radians
  bool contains(double c10, double c01) const {
    if (c10 == 0.0 && c01 == 0.0) return false;
    const double t = std::atan2(c01, c10);  // (-pi, pi]; the cone lies within (-pi/2, pi)
    return t >= theta_lo && t <= theta_hi;
  }
};

inline StableCone stable_cone(const DruckerWindow& w = {}, double tol_rad = 1e-12) {
  auto stable = [&](double t) {
    const double c10 = std::cos(t), c01 = std::sin(t);
    return detail::drucker_scan(
               [&](Mode m, double l) { return mooney_rivlin_trace_det(m, c10, c01, l).stable(); },
               w)
        .stable;
  };
  auto bisect = [&](double good, double bad) {
    while (std::abs(bad - good) > tol_rad) {
      const double mid = 0.5 * (good + bad);
      (stable(mid) ? good : bad) = mid;
    }
    return good;
  };
  constexpr double pi = std::numbers::pi;
  return {bisect(0.0, -0.5 * pi), bisect(0.5 * pi, pi)};
}

inline std::pair<double, double> stable_cone_angles(double strain_min = -0.9,
                                                    double strain_max = 9.0) {
  DruckerWindow w;
  w.strain_min = strain_min;
  w.strain_max = strain_max;
  const StableCone c = stable_cone(w);
  return {c.theta_lo, c.theta_hi};
}

}  // namespace calib::models

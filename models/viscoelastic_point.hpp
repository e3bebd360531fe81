// The viscoelastic material point (models/prony.hpp, docs/theory.md 1.9) driven through a
// homogeneous stretch history: uniaxial, equibiaxial or planar (pure shear), the free
// direction 3 traction-free. The reference for the FE engine's Gauss-point update
// (tests/fe/hex_viscoelastic_test.cpp) and the residual of a material-point fit of
// rate-dependent data (calib/fit/curve_fit.hpp).
//
// For a diagonal F all stresses and internal variables stay diagonal, so one history is
// three numbers per Prony term.
//
//   viscoelastic_incompressible  J = 1 exactly: (l, l^-1/2, l^-1/2), (l, l, l^-2), (l, 1, 1/l);
//       the pressure is eliminated by sigma_33 = 0: P_11 = (l1^2 S11 - l3^2 S33) / l1. Templated
//       on T so ceres::Jet flows through the law's constants and the Prony terms.
//   viscoelastic_compressible    the law's own volumetric response: the free stretch s solves
//       S_33 = 0 at each time (safeguarded secant on s; history updated with the converged s),
//       so a nearly incompressible law (nu 0.495) compares with an FE block. Plain doubles.
//
// The stretch history is piecewise linear between the given (t_k, l_k), and the update is the
// exact one of prony.hpp for S_D linear in time over each interval, so a history sampled at
// the points a user recorded is integrated at that resolution (refine with `substeps`).
//
// Example:
//   auto law = calib::models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
//   calib::models::PronySeries<double> p{1, {0.3}, {2.0}};
//   std::vector<double> t{0, 1, 10}, l{1, 1.5, 1.5};   // step, then hold
//   auto P = calib::models::viscoelastic_incompressible(calib::models::Mode::uniaxial, law, p, t,
//   l);
#pragma once

#include "models/homogeneous.hpp"
#include "models/incompressible.hpp"
#include "models/prony.hpp"
#include "models/tensor.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace calib::models {

namespace detail {

template <class T> using Diag = std::array<T, 3>;

// Diagonal PK2 of `law` at diagonal stretches l.
template <class Law, class T> Diag<T> diag_pk2(const Law& law, const Diag<T>& l) {
  const Mat3<T> F = diag_stretch(l[0], l[1], l[2]);
  const Mat3<T> S = law.pk2(F.transpose() * F);
  return {S(0, 0), S(1, 1), S(2, 2)};
}

// DEV X = X - (X : C) / 3 C^-1 for diagonal X and C = diag(l^2).
template <class T> Diag<T> dev_diag(const Diag<T>& X, const Diag<T>& l) {
  const T xc = (X[0] * l[0] * l[0] + X[1] * l[1] * l[1] + X[2] * l[2] * l[2]) / T(3.0);
  return {X[0] - xc / (l[0] * l[0]), X[1] - xc / (l[1] * l[1]), X[2] - xc / (l[2] * l[2])};
}

// One history: h[i] per term, S_D of the last state.
template <class T> struct DiagHistory {
  std::array<Diag<T>, kMaxPronyTerms> h{};
  Diag<T> sd{};
  bool started = false;
};

// Stress S = S0 - DEV(sum h) at state l after a step of dt from `hist` (not modified);
// `h_new`, `sd_new` receive the updated history.
template <class Law, class T>
Diag<T> viscous_state(const Law& law, const PronySeries<T>& p, const Diag<T>& l, double dt,
                      const DiagHistory<T>& hist, DiagHistory<T>& out) {
  const Diag<T> S0 = diag_pk2(law, l);
  const Diag<T> sd = dev_diag(S0, l);
  out = hist;
  out.sd = sd;
  Diag<T> H{T(0.0), T(0.0), T(0.0)};
  if (hist.started && p.active()) {
    const auto c = prony_step(p, dt);
    for (int i = 0; i < p.n; ++i)
      for (int k = 0; k < 3; ++k) {
        out.h[i][k] = c.a[i] * hist.h[i][k] + c.c1[i] * sd[k] + c.c0[i] * hist.sd[k];
        H[k] += out.h[i][k];
      }
  }
  out.started = true;
  const Diag<T> dH = dev_diag(H, l);
  return {S0[0] - dH[0], S0[1] - dH[1], S0[2] - dH[2]};
}

inline void check_history(const std::vector<double>& t, std::size_t nl, const char* who) {
  if (t.size() != nl || t.empty())
    throw std::invalid_argument(std::string(who) + ": time and stretch must have the same size");
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] >= t[k - 1]))
      throw std::invalid_argument(std::string(who) + ": time must not decrease (index " +
                                  std::to_string(k) + ")");
}

}  // namespace detail

// Nominal stress P_11 (MPa) at each (t_k, l_k), J = 1. Law: any law of the contract at scalar T
// (its volumetric part does not enter). substeps >= 1 splits every interval.
template <class Law, class T, class L>
std::vector<T> viscoelastic_incompressible(Mode m, const Law& law, const PronySeries<T>& p,
                                           const std::vector<double>& t,
                                           const std::vector<L>& lambda, int substeps = 1) {
  detail::check_history(t, lambda.size(), "viscoelastic_incompressible");
  using std::sqrt;
  auto stretches = [m](const T& l) -> detail::Diag<T> {
    switch (m) {
      case Mode::uniaxial: return {l, T(1.0) / sqrt(l), T(1.0) / sqrt(l)};
      case Mode::equibiaxial: return {l, l, T(1.0) / (l * l)};
      case Mode::planar: return {l, T(1.0), T(1.0) / l};
    }
    return {l, l, l};
  };
  std::vector<T> out;
  out.reserve(t.size());
  detail::DiagHistory<T> hist, next;
  T lprev = T(lambda[0]);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const int ns = (k == 0) ? 1 : substeps;
    const double dt = (k == 0) ? 0.0 : (t[k] - t[k - 1]) / ns;
    detail::Diag<T> S{};
    detail::Diag<T> ls{};
    for (int j = 1; j <= ns; ++j) {
      const T lk =
          (k == 0) ? T(lambda[0]) : lprev + (T(lambda[k]) - lprev) * (T(double(j)) / T(double(ns)));
      ls = stretches(lk);
      S = detail::viscous_state(law, p, ls, dt, hist, next);
      hist = next;
    }
    lprev = T(lambda[k]);
    out.push_back((ls[0] * ls[0] * S[0] - ls[2] * ls[2] * S[2]) / ls[0]);
  }
  return out;
}

struct ViscoelasticCompressible {
  std::vector<double> P;  // nominal P_11, MPa
  std::vector<double> s;  // the free stretch l_3
};

// Same history with the law's volumetric response; direction 2 follows the mode (uniaxial: = s,
// equibiaxial: = l, planar: 1).
template <class Law>
ViscoelasticCompressible viscoelastic_compressible(Mode m, const Law& law,
                                                   const PronySeries<double>& p,
                                                   const std::vector<double>& t,
                                                   const std::vector<double>& lambda,
                                                   int substeps = 1) {
  detail::check_history(t, lambda.size(), "viscoelastic_compressible");
  using D = detail::Diag<double>;
  auto stretches = [m](double l, double s) -> D {
    switch (m) {
      case Mode::uniaxial: return {l, s, s};
      case Mode::equibiaxial: return {l, l, s};
      case Mode::planar: return {l, 1.0, s};
    }
    return {l, s, s};
  };
  ViscoelasticCompressible out;
  detail::DiagHistory<double> hist, next;
  double lprev = lambda[0];
  double s = 1.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const int ns = (k == 0) ? 1 : substeps;
    const double dt = (k == 0) ? 0.0 : (t[k] - t[k - 1]) / ns;
    D S{}, ls{};
    for (int j = 1; j <= ns; ++j) {
      const double lk = (k == 0) ? lambda[0] : lprev + (lambda[k] - lprev) * j / ns;
      // S_33(s) = 0 by the secant method from the incompressible guess, safeguarded by a
      // bracket (S_33 rises with s).
      auto f = [&](double x) {
        return detail::viscous_state(law, p, stretches(lk, x), dt, hist, next)[2];
      };
      double x0 = (m == Mode::uniaxial)      ? 1.0 / std::sqrt(lk)
                  : (m == Mode::equibiaxial) ? 1.0 / (lk * lk)
                                             : 1.0 / lk;
      if (k > 0) x0 = s;
      double lo = x0, hi = x0, flo = f(lo), fhi = flo;
      for (int it = 0; it < 60 && (flo > 0.0 || fhi < 0.0); ++it) {
        const double d = 1e-4 * std::ldexp(1.0, it);
        if (flo > 0.0) {
          hi = lo, fhi = flo;
          lo = x0 * std::exp(-d), flo = f(lo);
        } else {
          lo = hi, flo = fhi;
          hi = x0 * std::exp(d), fhi = f(hi);
        }
      }
      if (!(flo <= 0.0 && fhi >= 0.0))
        throw std::runtime_error("viscoelastic_compressible: no lateral-stress root at index " +
                                 std::to_string(k));
      double x = 0.5 * (lo + hi);
      for (int it = 0; it < 200; ++it) {
        const double fx = f(x);
        if (fx == 0.0) break;
        (fx < 0.0 ? lo : hi) = x;
        (fx < 0.0 ? flo : fhi) = fx;
        double nx = lo - flo * (hi - lo) / (fhi - flo);  // regula falsi on the bracket
        if (!(nx > lo && nx < hi)) nx = 0.5 * (lo + hi);
        // Illinois-style: bisect if the bracket shrinks slowly.
        if (it % 4 == 3) nx = 0.5 * (lo + hi);
        if (std::abs(nx - x) <= 1e-15 * x || hi - lo <= 4e-16 * hi) {
          x = nx;
          break;
        }
        x = nx;
      }
      s = x;
      ls = stretches(lk, s);
      S = detail::viscous_state(law, p, ls, dt, hist, next);
      hist = next;
    }
    lprev = lambda[k];
    out.P.push_back(ls[0] * S[0]);
    out.s.push_back(s);
  }
  return out;
}

}  // namespace calib::models

// Closed-form and semi-closed-form homogeneous responses of the rubber laws
// (docs/theory.md 1.4 and 1.7 "homogeneous verification").
//
//   nominal_stress_incompressible, incompressible_basis  (models/incompressible.hpp)
//   homogeneous_compressible       any law with pk2(C) and cast<U>(): the free lateral stretch is
//       solved by Newton for zero lateral stress, so a nearly incompressible law (nu = 0.495)
//       can be compared with a single element and with the incompressible limit.
//
// Everything is templated on the scalar so ceres::Jet flows through: a curve fit differentiates
// the responses with respect to C10, C01 (and nu).
//
// Example:
//   using calib::models::Mode;
//   double P = calib::models::nominal_stress_incompressible(Mode::uniaxial, 0.5, 4.2, 1.5);
//   calib::models::MooneyRivlin027<double> mr{0.5, 4.2, 0.495};
//   auto st = calib::models::homogeneous_compressible(Mode::uniaxial, mr, 1.5);  // st.P, st.l2
#pragma once

#include "models/incompressible.hpp"
#include "models/tensor.hpp"

#include <ceres/jet.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace calib::models {

// Plain double value of a (possibly nested) Jet; used only for convergence tests and starting
// guesses, never for the returned value, so derivatives are not cut.
inline double value_of(double x) { return x; }
template <class T, int N> double value_of(const ceres::Jet<T, N>& x) { return value_of(x.a); }

template <class T> struct HomogeneousState {
  T l1, l2, l3;  // principal stretches (1 = loading direction)
  T P;           // nominal (1st PK) stress in direction 1: P11 = l1 S11
};

namespace detail {
// Scalar type of a law template instance, e.g. MooneyRivlin027<double> -> double.
template <class Law> struct law_scalar;
template <template <class> class L, class S> struct law_scalar<L<S>> { using type = S; };
}  // namespace detail

// Homogeneous state of a compressible law with the lateral stress free:
//   uniaxial (l, s, s), equibiaxial (l, l, s), planar (l, 1, s); s solves S_33(l1, l2, s) = 0.
// For a diagonal F the PK2 and Cauchy stresses are diagonal with sigma_i = l_i^2 S_i / J, so
// S_33 = 0 is the same condition as zero lateral Cauchy (and nominal) stress.
//
// Solve: bracket + safeguarded Newton on the values (robust at low PR and large compression),
// then Newton steps run in T from the converged value, so that when T is a Jet the derivative
// parts of s satisfy ds/dp = -f_p/f_s (implicit-function theorem) and P carries the exact total
// derivative with respect to the law's parameters and lambda. The Newton slope dS_33/ds is a
// central difference of the value (relative error ~1e-10): the T iteration s <- s - f(s)/f_s~
// has the fixed point f(s) = 0 in every Jet component whatever the slope, and with a slope this
// accurate each step contracts the derivative error by ~1e-10. (An exact slope by one more Jet
// direction is not available: a law cast to a nested Jet<Jet<..>> does not compile because the
// laws write T(2.0) and Jet's scalar constructor is explicit.) The value is converged to a few
// ulp of s; throws if no root is bracketed or the solve stalls.
// Note (MAT_027): D = [A(5nu-2) + B(11nu-5)] / [2(1-2nu)] is negative for PR below
// (2A + 5B)/(5A + 11B) (0.452 for A = 0.5, B = 4.2): the volumetric term is then not convex
// and at finite strain a zero-lateral-stress state need not exist; this throws rather than
// return a wrong state.
//
// T must be constructible from the law's scalar (a double law with a Jet lambda is fine; a Jet
// law needs a Jet lambda: pass T(lambda)).
template <class Law, class T>
HomogeneousState<T> homogeneous_compressible(Mode m, const Law& law, const T& lambda) {
  using S = typename detail::law_scalar<Law>::type;
  static_assert(std::is_constructible_v<T, S>,
                "homogeneous_compressible: pass lambda in the law's scalar type (e.g. T(lambda) "
                "for a Jet law)");
  const auto law_t = law.template cast<T>();

  const double lv = value_of(lambda);
  if (!(lv > 0.0)) throw std::invalid_argument("homogeneous_compressible: stretch must be > 0");

  // Stretch in direction 2: tied to s (uniaxial) or fixed.
  auto l2_of = [&](const T& s) -> T {
    switch (m) {
      case Mode::uniaxial: return s;
      case Mode::equibiaxial: return lambda;
      case Mode::planar: return T(1.0);
    }
    return s;
  };
  auto lateral = [&](const T& s) -> T {
    const Mat3<T> F = diag_stretch(lambda, l2_of(s), s);
    return law_t.pk2(F.transpose() * F)(2, 2);
  };
  // Incompressible starting guess (docs/theory.md 1.4 paths).
  double s0 = 1.0;
  switch (m) {
    case Mode::uniaxial: s0 = 1.0 / std::sqrt(lv); break;
    case Mode::equibiaxial: s0 = 1.0 / (lv * lv); break;
    case Mode::planar: s0 = 1.0 / lv; break;
  }

  constexpr double kEps = 2.220446049250313e-16;
  auto fv = [&](double x) { return value_of(lateral(T(x))); };
  auto slope = [&](double x) {
    const double h = 1e-6 * x;
    return (fv(x + h) - fv(x - h)) / (2.0 * h);
  };
  const std::string where =
      " (mode " + std::string(to_string(m)) + ", stretch " + std::to_string(lv) + ")";

  // 1. Bracket the root on the values: the lateral stress rises with the lateral stretch
  //    (f < 0 squeezed, f > 0 stretched). The root is near the incompressible guess s0 (offset
  //    ~ J - 1), so search outwards from s0 in growing log-steps, 1e-4 * 2^k, which finds the
  //    nearest sign change (a far one can exist for laws with D < 0, see the MAT_027 note).
  double a = s0, b = s0, fa = fv(s0), fb = fa;
  for (int k = 0; k < 24 && (fa > 0.0 || fb < 0.0); ++k) {
    const double d = 1e-4 * std::ldexp(1.0, k);
    if (fa > 0.0) {
      b = a;
      fb = fa;
      a = s0 * std::exp(-d);
      fa = fv(a);
    } else {
      a = b;
      fa = fb;
      b = s0 * std::exp(d);
      fb = fv(b);
    }
  }
  if (!(fa <= 0.0 && fb >= 0.0))
    throw std::runtime_error("homogeneous_compressible: no lateral-stress root" + where);

  // 2. Safeguarded Newton on the values (bisection whenever the step leaves the bracket): plain
  //    Newton from the incompressible guess can cycle at low PR under large compression.
  double sv = (fa == 0.0) ? a : (fb == 0.0) ? b : s0;
  if (!(sv > a && sv < b)) sv = 0.5 * (a + b);
  bool converged = (fa == 0.0 || fb == 0.0);
  for (int it = 0; it < 200 && !converged; ++it) {
    const double f = fv(sv);
    if (f == 0.0) break;
    (f < 0.0 ? a : b) = sv;
    const double fs = slope(sv);
    double next = (fs > 0.0) ? sv - f / fs : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    const double step = std::abs(next - sv);
    sv = next;
    converged = step <= 4.0 * kEps * sv || (b - a) <= 4.0 * kEps * b;
  }
  if (!converged && fv(sv) != 0.0)
    throw std::runtime_error("homogeneous_compressible: lateral solve did not converge" + where);

  // 3. Newton steps in T from the converged value with the (value) slope there: the value moves
  //    by round-off only, and each step carries the derivative parts to within ~1e-10 of the
  //    implicit-function values; three steps reach round-off.
  const double fs = slope(sv);
  if (!(std::abs(fs) > 0.0))
    throw std::runtime_error("homogeneous_compressible: singular lateral stiffness" + where);
  T s = T(sv);
  for (int k = 0; k < 3; ++k) s = s - lateral(s) / fs;
  // 4. Plain doubles: where the lateral stress is the difference of large terms (stretch ~9,
  //    PR 0.46: terms ~1e3 MPa, evaluation noise ~1e-11 MPa, i.e. tens of ulps of the stress,
  //    more with one compiler's operation order than another's) the Newton steps end a few
  //    ulps of s off the best double. Take the double within +-16 ulp of s whose lateral
  //    stress is smallest in magnitude: the answer no longer depends on how the compiler
  //    orders the cancelling terms. (A Jet keeps step 3's value: its derivative parts are
  //    what matters there, and ulps of the value do not change them.)
  if constexpr (std::is_same_v<T, double>) {
    double best = s, best_f = std::abs(lateral(s));
    double x = s;
    for (int k = 0; k < 16; ++k) x = std::nextafter(x, 0.0);
    for (int k = -16; k <= 16; ++k, x = std::nextafter(x, 1e300)) {
      const double f = std::abs(lateral(x));
      if (f < best_f) best = x, best_f = f;
    }
    s = best;
  }

  HomogeneousState<T> out;
  out.l1 = lambda;
  out.l2 = l2_of(s);
  out.l3 = s;
  const Mat3<T> F = diag_stretch(out.l1, out.l2, out.l3);
  const Mat3<T> Sg = law_t.pk2(F.transpose() * F);
  out.P = out.l1 * Sg(0, 0);
  return out;
}

}  // namespace calib::models

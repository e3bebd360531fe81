// Yeoh rubber (docs/theory.md 1.8; Yeoh 1993, Rubber Chem. Technol. 66; Abaqus *HYPERELASTIC,
// YEOH; LS-DYNA *MAT_HYPERELASTIC_RUBBER (MAT_077_H) with N = 0 and C10, C20, C30): a three-term
// polynomial in the first isochoric invariant with the volumetric term of the split
// Mooney-Rivlin form (docs/theory.md 1.5),
//   W = C10 (I1bar-3) + C20 (I1bar-3)^2 + C30 (I1bar-3)^3 + (J-1)^2 / D1,
//   D1 = 3(1-2nu) / [mu0 (1+nu)],  mu0 = 2 C10  (small-strain shear modulus),
// so K0 = 2/D1 = 2 mu0 (1+nu) / (3(1-2nu)): the bulk modulus Abaqus takes from D1 and LS-DYNA's
// MAT_077_H computes from PR (its W_H = K/2 (J-1)^2), the same convention as
// MooneyRivlinSplit::from_nu. With C20 = C30 = 0 it is neo-Hookean, and then equal to
// MooneyRivlinSplit with C01 = 0.
//
// A rubber law of the open material contract (rubber_law.hpp); C10 is MaterialSet::A1 (the
// paper's A1 is C10 in both laws), C20 and C30 are MaterialSet::C20, C30.
//
// Example:
//   auto y = calib::models::Yeoh<double>::from_nu(0.9, -0.05, 0.01, 0.495);
//   auto P = calib::models::homogeneous_compressible(calib::models::Mode::uniaxial, y, 1.5).P;
#pragma once

#include "models/incompressible.hpp"
#include "models/kernel_algebra.hpp"
#include "models/material_set.hpp"
#include "models/tensor.hpp"

#include <array>
#include <cmath>
#include <string_view>

namespace calib::models {

template <class T> struct Yeoh {
  T C10, C20, C30;  // MPa
  T D1;             // 1/MPa, K0 = 2/D1

  static constexpr std::string_view kName = "yeoh";
  // Bounds: physical admissibility (C10 sets mu0 = 2 C10 and must stay positive; C20 < 0 is
  // the usual filled-rubber softening at moderate strain), scales their typical magnitudes.
  static constexpr std::array<LawParameter, 4> kParameters{{
      {"C10", &MaterialSet::A1, 0.5, 1e-3, 20.0, 1.0, "MPa", true},
      {"C20", &MaterialSet::C20, 0.0, -5.0, 5.0, 0.1, "MPa", false},
      {"C30", &MaterialSet::C30, 0.0, -1.0, 1.0, 0.01, "MPa", false},
      {"nu", &MaterialSet::nu, 0.495, 0.46, 0.4999, 0.01, "-", false},
  }};
  static Yeoh from_nu(const T& c10, const T& c20, const T& c30, const T& nu) {
    const T mu0 = T(2.0) * c10;
    return {c10, c20, c30, T(3.0) * (T(1.0) - T(2.0) * nu) / (mu0 * (T(1.0) + nu))};
  }
  static Yeoh from_material(const MaterialSet& m) {
    return from_nu(T(m.A1), T(m.C20), T(m.C30), T(m.nu));
  }

  template <class U> Yeoh<U> cast() const { return {U(C10), U(C20), U(C30), U(D1)}; }

  T shear_modulus() const { return T(2.0) * C10; }
  T bulk_modulus() const { return T(2.0) / D1; }

  // dW/dI1bar and d2W/dI1bar^2 at x = I1bar - 3.
  T W1(const T& x) const { return C10 + x * (T(2.0) * C20 + T(3.0) * C30 * x); }
  T W11(const T& x) const { return T(2.0) * C20 + T(6.0) * C30 * x; }

  T energy(const Mat3<T>& Cg) const {
    using std::pow;
    using std::sqrt;
    const T J = sqrt(Cg.determinant());
    const T x = pow(J, -2.0 / 3.0) * Cg.trace() - T(3.0);
    return x * (C10 + x * (C20 + x * C30)) + (J - T(1.0)) * (J - T(1.0)) / D1;
  }

  // S = J p C^-1 + J^-2/3 DEV(Sbar),  Sbar = 2 W1 I,  DEV(X) = X - (X:C)/3 C^-1,
  // p = 2 (J-1)/D1  (docs/theory.md 1.5 with C01 = 0 and C10 -> W1)
  Mat3<T> pk2(const Mat3<T>& Cg) const {
    using std::pow;
    using std::sqrt;
    const T J = sqrt(Cg.determinant());
    const T Jm23 = pow(J, -2.0 / 3.0);
    const Mat3<T> Ci = Cg.inverse();
    const T I1 = Cg.trace();
    const T w1 = W1(Jm23 * I1 - T(3.0));
    const Mat3<T> dev = T(2.0) * w1 * (Mat3<T>::Identity() - (I1 / T(3.0)) * Ci);
    const T p = T(2.0) * (J - T(1.0)) / D1;
    return J * p * Ci + Jm23 * dev;
  }

  // sigma = p I + (2/J) W1 dev(bbar)
  Mat3<T> cauchy(const Mat3<T>& F) const {
    using std::pow;
    const T J = F.determinant();
    const Mat3<T> bb = pow(J, -2.0 / 3.0) * (F * F.transpose());
    const T I1b = bb.trace();
    const Mat3<T> dev = bb - (I1b / T(3.0)) * Mat3<T>::Identity();
    const T p = T(2.0) * (J - T(1.0)) / D1;
    return p * Mat3<T>::Identity() + (T(2.0) / J) * W1(I1b - T(3.0)) * dev;
  }

  // Incompressible limit: P = 2 (l - l^-k) W1(I1 - 3) on the modes of docs/theory.md 1.4.
  T nominal_incompressible(Mode m, const T& lambda) const {
    T I1, I2;
    incompressible_invariants(m, lambda, I1, I2);
    return nominal_stress_incompressible_i1i2(m, W1(I1 - T(3.0)), T(0.0), lambda);
  }

  // Explicit hex kernel form (calib/fe/hex8_kernel.hpp): the split kernel of
  // MooneyRivlinSplit with C01 = 0 and C10 -> W1(I1bar - 3), I1bar = theta^(-2/3) tr C_bar.
  struct Kernel {
    static constexpr bool kNeedsThetaM23 = true;  // the caller puts theta^(-2/3) in e[0]
    double C10, C20, C30, invD1, K, G;
    explicit Kernel(const Yeoh<double>& m)
        : C10(m.C10),
          C20(m.C20),
          C30(m.C30),
          invD1(1.0 / m.D1),
          K(m.bulk_modulus()),
          G(m.shear_modulus()) {}
    // e[1] = theta p, e[2] = 1/theta^2.
    void element(double theta, double e[3]) const {
      e[1] = theta * 2.0 * (theta - 1.0) * invD1;
      e[2] = 1.0 / (theta * theta);
    }
    void pk2(const double c[6], const double e[3], double S[6]) const {
      double ad[6];
      voigt::adjugate_sym(c, ad);
      const double t23 = e[0];
      const double I1 = c[0] + c[1] + c[2];
      const double x = t23 * I1 - 3.0;
      const double k1 = 2.0 * (C10 + x * (2.0 * C20 + 3.0 * C30 * x));
      const double SbC = k1 * I1;  // Sbar : C_bar, as MooneyRivlinSplit::Kernel with C01 = 0
      const double ka = (e[1] - t23 * SbC / 3.0) * e[2];
      for (int i = 0; i < 3; ++i) S[i] = t23 * k1 + ka * ad[i];
      for (int i = 3; i < 6; ++i) S[i] = ka * ad[i];
    }
  };

  // Static path form (calib/fe/hex8_stiffness.cpp) at F_bar, volume ratio theta:
  //   tau~ = 2 W1 b~,  c~ = 4 W11 b~ (x) b~  (the push-forward of 4 d2W/dCbar dCbar for W(I1)),
  // assembled with the volumetric part by voigt::split_spatial.
  struct Tangent {
    double C10, C20, C30, invD1;
    explicit Tangent(const Yeoh<double>& m)
        : C10(m.C10), C20(m.C20), C30(m.C30), invD1(1.0 / m.D1) {}
    void eval(const double b[6], double theta, double tau[6], voigt::Tangent& D) const {
      const double c3 = std::cbrt(theta);
      const double t23 = 1.0 / (c3 * c3);
      double bt[6], tt[6];
      for (int p = 0; p < 6; ++p) bt[p] = t23 * b[p];
      const double x = bt[0] + bt[1] + bt[2] - 3.0;
      const double w1 = C10 + x * (2.0 * C20 + 3.0 * C30 * x);
      for (int p = 0; p < 6; ++p) tt[p] = 2.0 * w1 * bt[p];
      const double pr = 2.0 * (theta - 1.0) * invD1, prt = 2.0 * (2.0 * theta - 1.0) * invD1;
      voigt::set_zero(D);
      voigt::add_outer(D, 4.0 * (2.0 * C20 + 6.0 * C30 * x), bt, bt);
      voigt::split_spatial(tt, theta, pr, prt, tau, D);
    }
  };
};

}  // namespace calib::models

// Mooney-Rivlin rubber in the two forms calib needs (docs/theory.md section 1).
//
//   MooneyRivlin027<T>  LS-DYNA *MAT_MOONEY-RIVLIN_RUBBER (MAT_027): coupled invariants of C,
//       W = A (I1-3) + B (I2-3) + C (I3^-2 - 1) + D (I3-1)^2,
//       C = A/2 + B,  D = [A(5nu-2) + B(11nu-5)] / [2(1-2nu)]            [LSK *MAT_027]
//     The C term makes F = I stress free, D sets the small-strain Poisson ratio to PR exactly.
//
//   MooneyRivlinSplit<T> the deviatoric/volumetric split (Abaqus *HYPERELASTIC, MOONEY-RIVLIN;
//     [KM07] Eq. 1): W = C10 (I1bar-3) + C01 (I2bar-3) + (J-1)^2 / D1.
//
// Both give mu0 = 2(A+B) = 2(C10+C01) and the same incompressible limit; they differ under
// finite volume change. A1 == A == C10, A2 == B == C01 (paper notation).
//
// Every law is a value type templated on the scalar, so ceres::Jet flows through it: the
// parameters are T as well, which lets a fit differentiate a response with respect to A, B.
// Both are rubber laws of the open material contract (rubber_law.hpp lists what a law
// provides: energy, pk2, cauchy, moduli, name, parameters, factory, the explicit kernel's and
// the static path's plain-double forms).
//
// Example:
//   calib::models::MooneyRivlin027<double> mr{0.5, 4.2, 0.495};
//   Mat3<double> F = diag_stretch(1.2, 0.92, 0.92);
//   Mat3<double> S = mr.pk2(F.transpose() * F);
#pragma once

#include "models/incompressible.hpp"
#include "models/kernel_algebra.hpp"
#include "models/material_set.hpp"
#include "models/tensor.hpp"

#include <array>
#include <cmath>
#include <string_view>

namespace calib::models {

// Small-strain moduli shared by both forms (docs/theory.md 1.2, 1.5).
template <class T> T shear_modulus(const T& a1, const T& a2) { return T(2.0) * (a1 + a2); }
template <class T> T bulk_modulus_from_nu(const T& mu0, const T& nu) {
  return T(2.0) * mu0 * (T(1.0) + nu) / (T(3.0) * (T(1.0) - T(2.0) * nu));
}
// Its inverse: the Poisson ratio of bulk modulus K and shear modulus mu.
template <class T> T nu_from_moduli(const T& K, const T& mu) {
  return (T(3.0) * K - T(2.0) * mu) / (T(2.0) * (T(3.0) * K + mu));
}

template <class T> struct Invariants { T I1, I2, I3; };

template <class T> Invariants<T> invariants(const Mat3<T>& C) {
  const T I1 = C.trace();
  const T I2 = T(0.5) * (I1 * I1 - (C * C).trace());
  const T I3 = C.determinant();
  return {I1, I2, I3};
}

template <class T> struct MooneyRivlin027 {
  T A;   // = A1 = C10, MPa
  T B;   // = A2 = C01, MPa
  T nu;  // PR on the card

  static constexpr std::string_view kName = "mat027";
  // Bounds: physical admissibility, not prior knowledge. nu < 0.5 (D blows up at 0.5), and
  // above ~0.45 because a lower PR makes D < 0 (models/homogeneous.hpp MAT_027 note).
  static constexpr std::array<LawParameter, 3> kParameters{{
      {"A1", &MaterialSet::A1, 0.5, -5.0, 20.0, 1.0, "MPa", true},
      {"A2", &MaterialSet::A2, 4.2, -5.0, 20.0, 1.0, "MPa", true},
      {"nu", &MaterialSet::nu, 0.495, 0.46, 0.4999, 0.01, "-", false},
  }};
  static MooneyRivlin027 from_material(const MaterialSet& m) { return {T(m.A1), T(m.A2), T(m.nu)}; }

  template <class U> MooneyRivlin027<U> cast() const { return {U(A), U(B), U(nu)}; }

  T C() const { return T(0.5) * A + B; }
  T D() const {
    return (A * (T(5.0) * nu - T(2.0)) + B * (T(11.0) * nu - T(5.0))) /
           (T(2.0) * (T(1.0) - T(2.0) * nu));
  }
  T shear_modulus() const { return models::shear_modulus(A, B); }
  T bulk_modulus() const { return bulk_modulus_from_nu(shear_modulus(), nu); }

  T energy(const Mat3<T>& Cg) const {
    const auto inv = invariants(Cg);
    const T d = inv.I3 - T(1.0);
    return A * (inv.I1 - T(3.0)) + B * (inv.I2 - T(3.0)) +
           C() * (T(1.0) / (inv.I3 * inv.I3) - T(1.0)) + D() * d * d;
  }

  // dW/dI3 and d2W/dI3^2 (the only non-constant derivatives of W in the invariants).
  T W3(const T& I3) const { return T(-2.0) * C() / (I3 * I3 * I3) + T(2.0) * D() * (I3 - T(1.0)); }
  T W33(const T& I3) const { return T(6.0) * C() / (I3 * I3 * I3 * I3) + T(2.0) * D(); }

  // S = 2 [ (W1 + I1 W2) I - W2 C + I3 W3 C^-1 ]   (docs/theory.md 1.3)
  Mat3<T> pk2(const Mat3<T>& Cg) const {
    const auto inv = invariants(Cg);
    return T(2.0) *
           ((A + inv.I1 * B) * Mat3<T>::Identity() - B * Cg + inv.I3 * W3(inv.I3) * Cg.inverse());
  }

  // sigma = (2/J) [ (W1 + I1 W2) b - W2 b^2 + I3 W3 I ]
  Mat3<T> cauchy(const Mat3<T>& F) const {
    const Mat3<T> b = F * F.transpose();
    const auto inv = invariants(b);
    const T J = F.determinant();
    return (T(2.0) / J) *
           ((A + inv.I1 * B) * b - B * (b * b) + inv.I3 * W3(inv.I3) * Mat3<T>::Identity());
  }

  // Closed-form material tangent dS/dE = 4 d2W/dCdC in Voigt form (engineering shears):
  //   4 [ W2 (I(x)I - II) + I3 (W3 + I3 W33) Ci(x)Ci - I3 W3 (Ci (.) Ci) ]   (docs/theory.md 1.3)
  Mat6<T> tangent(const Mat3<T>& Cg) const {
    const auto inv = invariants(Cg);
    const Mat3<T> Ci = Cg.inverse();
    const Mat3<T> I = Mat3<T>::Identity();
    const T w3 = W3(inv.I3);
    const T a = inv.I3 * (w3 + inv.I3 * W33(inv.I3));
    const T c = inv.I3 * w3;
    Mat6<T> D;
    for (int p = 0; p < 6; ++p) {
      const int i = kVoigtPairs[p][0], j = kVoigtPairs[p][1];
      for (int q = 0; q < 6; ++q) {
        const int k = kVoigtPairs[q][0], l = kVoigtPairs[q][1];
        const T sym_II = T(0.5) * (I(i, k) * I(j, l) + I(i, l) * I(j, k));
        const T sym_CC = T(0.5) * (Ci(i, k) * Ci(j, l) + Ci(i, l) * Ci(j, k));
        D(p, q) =
            T(4.0) * (B * (I(i, j) * I(k, l) - sym_II) + a * Ci(i, j) * Ci(k, l) - c * sym_CC);
      }
    }
    return D;
  }

  // Nominal stress of the incompressible limit (homogeneous.hpp; docs/theory.md 1.4).
  T nominal_incompressible(Mode m, const T& lambda) const {
    return nominal_stress_incompressible(m, A, B, lambda);
  }

  // Explicit hex kernel form (calib/fe/hex8_kernel.hpp), plain doubles from docs/theory.md 1.3:
  // element constants from theta (det C_bar = theta^2 exactly), then S_bar(C_bar).
  struct Kernel {
    static constexpr bool kNeedsThetaM23 = false;  // e[0] needs no theta^(-2/3)
    double A, B, Cc, D, K, G;
    explicit Kernel(const MooneyRivlin027<double>& m)
        : A(m.A), B(m.B), Cc(m.C()), D(m.D()), K(m.bulk_modulus()), G(m.shear_modulus()) {}
    // e[0] = W3(I3 = theta^2), element-constant because det C_bar = theta^2.
    void element(double theta, double e[3]) const {
      const double I3 = theta * theta;
      e[0] = -2.0 * Cc / (I3 * I3 * I3) + 2.0 * D * (I3 - 1.0);
      e[1] = e[2] = 0.0;
    }
    // S = 2 [(A + I1 B) I - B C + I3 W3 C^-1],  I3 C^-1 = adj(C)
    void pk2(const double c[6], const double e[3], double S[6]) const {
      double ad[6];
      voigt::adjugate_sym(c, ad);
      const double k1 = 2.0 * (A + (c[0] + c[1] + c[2]) * B);
      const double w = 2.0 * e[0];
      for (int i = 0; i < 3; ++i) S[i] = k1 - 2.0 * B * c[i] + w * ad[i];
      for (int i = 3; i < 6; ++i) S[i] = -2.0 * B * c[i] + w * ad[i];
    }
  };

  // Static path form (calib/fe/hex8_stiffness.cpp): Kirchhoff stress and spatial tangent at
  // F_bar (b = F_bar F_bar^T, det b = theta^2), the push-forward of tangent() above:
  //   tau = 2 [(A + I1 B) b - B b^2 + I3 W3 I],  I3 = theta^2
  //   c   = 4 [B (b (x) b - b (.) b) + I3 (W3 + I3 W33) I (x) I - I3 W3 II]
  struct Tangent {
    double A, B, Cc, Dd;
    explicit Tangent(const MooneyRivlin027<double>& m) : A(m.A), B(m.B), Cc(m.C()), Dd(m.D()) {}
    void eval(const double b[6], double theta, double tau[6], voigt::Tangent& D) const {
      using voigt::kOne;
      const double I3 = theta * theta;
      const double W3 = -2.0 * Cc / (I3 * I3 * I3) + 2.0 * Dd * (I3 - 1.0);
      const double W33 = 6.0 * Cc / (I3 * I3 * I3 * I3) + 2.0 * Dd;
      const double I1 = b[0] + b[1] + b[2];
      double bb[6];
      voigt::sym_square(b, bb);
      for (int p = 0; p < 6; ++p)
        tau[p] = 2.0 * ((A + I1 * B) * b[p] - B * bb[p] + I3 * W3 * kOne[p]);
      voigt::set_zero(D);
      voigt::add_outer(D, 4.0 * B, b, b);
      voigt::add_odot(D, -4.0 * B, b);
      voigt::add_outer(D, 4.0 * I3 * (W3 + I3 * W33), kOne, kOne);
      voigt::add_odot(D, -4.0 * I3 * W3, kOne);
    }
  };
};

template <class T> struct MooneyRivlinSplit {
  T C10;  // MPa
  T C01;  // MPa
  T D1;   // 1/MPa, K0 = 2/D1

  static constexpr std::string_view kName = "split";
  static constexpr std::array<LawParameter, 3> kParameters = MooneyRivlin027<T>::kParameters;
  static MooneyRivlinSplit from_material(const MaterialSet& m) {
    return from_nu(T(m.A1), T(m.A2), T(m.nu));
  }

  template <class U> MooneyRivlinSplit<U> cast() const { return {U(C10), U(C01), U(D1)}; }

  // D1 from the small-strain Poisson ratio (docs/theory.md 1.5): D1 = 3(1-2nu) / [mu0 (1+nu)].
  static MooneyRivlinSplit from_nu(const T& c10, const T& c01, const T& nu) {
    const T mu0 = models::shear_modulus(c10, c01);
    return {c10, c01, T(3.0) * (T(1.0) - T(2.0) * nu) / (mu0 * (T(1.0) + nu))};
  }
  T shear_modulus() const { return models::shear_modulus(C10, C01); }
  T bulk_modulus() const { return T(2.0) / D1; }

  T energy(const Mat3<T>& Cg) const {
    using std::pow;
    const auto inv = invariants(Cg);
    const T J = sqrt_(inv.I3);
    const T Jm23 = pow(J, -2.0 / 3.0);
    const T I1b = Jm23 * inv.I1;
    const T I2b = Jm23 * Jm23 * inv.I2;
    return C10 * (I1b - T(3.0)) + C01 * (I2b - T(3.0)) + (J - T(1.0)) * (J - T(1.0)) / D1;
  }

  // S = J p C^-1 + J^-2/3 DEV(Sbar),  Sbar = 2[(C10 + C01 I1bar) I - C01 Cbar],
  // DEV(X) = X - (X:C)/3 C^-1,  p = 2 (J-1)/D1   (docs/theory.md 1.5)
  Mat3<T> pk2(const Mat3<T>& Cg) const {
    using std::pow;
    const auto inv = invariants(Cg);
    const T J = sqrt_(inv.I3);
    const T Jm23 = pow(J, -2.0 / 3.0);
    const Mat3<T> Ci = Cg.inverse();
    const Mat3<T> Cb = Jm23 * Cg;
    const T I1b = Cb.trace();
    const Mat3<T> Sb = T(2.0) * ((C10 + C01 * I1b) * Mat3<T>::Identity() - C01 * Cb);
    const T SbC = (Sb.array() * Cg.array()).sum();
    const Mat3<T> dev = Sb - (SbC / T(3.0)) * Ci;
    const T p = T(2.0) * (J - T(1.0)) / D1;
    return J * p * Ci + Jm23 * dev;
  }

  // sigma = p I + (2/J) dev[(C10 + C01 I1bar) bbar - C01 bbar^2]
  Mat3<T> cauchy(const Mat3<T>& F) const {
    using std::pow;
    const T J = F.determinant();
    const Mat3<T> bb = pow(J, -2.0 / 3.0) * (F * F.transpose());
    const T I1b = bb.trace();
    Mat3<T> tau = (C10 + C01 * I1b) * bb - C01 * (bb * bb);
    tau -= (tau.trace() / T(3.0)) * Mat3<T>::Identity();
    const T p = T(2.0) * (J - T(1.0)) / D1;
    return p * Mat3<T>::Identity() + (T(2.0) / J) * tau;
  }

  T nominal_incompressible(Mode m, const T& lambda) const {
    return nominal_stress_incompressible(m, C10, C01, lambda);
  }

  // Explicit hex kernel form (calib/fe/hex8_kernel.hpp), docs/theory.md 1.5 in plain doubles.
  struct Kernel {
    static constexpr bool kNeedsThetaM23 = true;  // the caller puts theta^(-2/3) in e[0]
    double C10, C01, invD1, K, G;
    explicit Kernel(const MooneyRivlinSplit<double>& m)
        : C10(m.C10), C01(m.C01), invD1(1.0 / m.D1), K(m.bulk_modulus()), G(m.shear_modulus()) {}
    // e[1] = theta p, e[2] = 1/theta^2.
    void element(double theta, double e[3]) const {
      e[1] = theta * 2.0 * (theta - 1.0) * invD1;
      e[2] = 1.0 / (theta * theta);
    }
    // S = J p C^-1 + J^-2/3 DEV(Sb), Sb = 2[(C10 + C01 I1b) I - C01 Cb], Cb = J^-2/3 C, J = theta.
    void pk2(const double c[6], const double e[3], double S[6]) const {
      double ad[6];
      voigt::adjugate_sym(c, ad);
      const double t23 = e[0];
      const double I1 = c[0] + c[1] + c[2];
      const double k1 = 2.0 * (C10 + C01 * t23 * I1);
      const double k2 = -2.0 * C01 * t23;
      const double CC =
          c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + 2.0 * (c[3] * c[3] + c[4] * c[4] + c[5] * c[5]);
      const double SbC = k1 * I1 + k2 * CC;
      const double ka = (e[1] - t23 * SbC / 3.0) * e[2];
      for (int i = 0; i < 3; ++i) S[i] = t23 * (k1 + k2 * c[i]) + ka * ad[i];
      for (int i = 3; i < 6; ++i) S[i] = t23 * k2 * c[i] + ka * ad[i];
    }
  };

  // Static path form (calib/fe/hex8_stiffness.cpp) at F_bar, volume ratio theta:
  //   tau~ = 2 [(C10 + C01 I1~) b~ - C01 b~^2],  b~ = theta^-2/3 b,
  //   c~ = 4 C01 [b~ (x) b~ - b~ (.) b~],  p = 2 (theta - 1) / D1,  p~ = 2 (2 theta - 1) / D1,
  // assembled as in voigt::split_spatial (written out here: the same operations in the same
  // order as the static path has always used, so its results stay bit for bit).
  struct Tangent {
    double C10, C01, invD1;
    explicit Tangent(const MooneyRivlinSplit<double>& m)
        : C10(m.C10), C01(m.C01), invD1(1.0 / m.D1) {}
    void eval(const double b[6], double theta, double tau[6], voigt::Tangent& D) const {
      using voigt::kOne;
      const double c3 = std::cbrt(theta);
      const double t23 = 1.0 / (c3 * c3);
      double bt[6], bt2[6], tt[6], dt[6];
      for (int p = 0; p < 6; ++p) bt[p] = t23 * b[p];
      voigt::sym_square(bt, bt2);
      const double I1t = bt[0] + bt[1] + bt[2];
      for (int p = 0; p < 6; ++p) tt[p] = 2.0 * ((C10 + C01 * I1t) * bt[p] - C01 * bt2[p]);
      const double trt = tt[0] + tt[1] + tt[2];
      for (int p = 0; p < 6; ++p) dt[p] = tt[p] - trt / 3.0 * kOne[p];
      const double pr = 2.0 * (theta - 1.0) * invD1, prt = 2.0 * (2.0 * theta - 1.0) * invD1;
      for (int p = 0; p < 6; ++p) tau[p] = theta * pr * kOne[p] + dt[p];
      voigt::set_zero(D);
      voigt::add_outer(D, 4.0 * C01, bt, bt);
      voigt::add_odot(D, -4.0 * C01, bt);
      voigt::deviatoric_projection(D);
      // (2/3) tr(tau~) PP
      voigt::add_odot(D, 2.0 / 3.0 * trt, kOne);
      voigt::add_outer(D, -2.0 / 9.0 * trt, kOne, kOne);
      voigt::add_outer(D, -2.0 / 3.0, kOne, dt);
      voigt::add_outer(D, -2.0 / 3.0, dt, kOne);
      voigt::add_outer(D, theta * prt, kOne, kOne);
      voigt::add_odot(D, -2.0 * theta * pr, kOne);
    }
  };

 private:
  static T sqrt_(const T& x) {
    using std::sqrt;
    return sqrt(x);
  }
};

}  // namespace calib::models

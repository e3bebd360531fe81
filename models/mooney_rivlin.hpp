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
// The contract is energy(C), pk2(C) (= 2 dW/dC), cauchy(F); the material tangent comes from
// the closed form (MAT_027) or from tangent_by_jet() in tangent.hpp (any law).
//
// Example:
//   calib::models::MooneyRivlin027<double> mr{0.5, 4.2, 0.495};
//   Mat3<double> F = diag_stretch(1.2, 0.92, 0.92);
//   Mat3<double> S = mr.pk2(F.transpose() * F);
#pragma once

#include "models/tensor.hpp"

#include <cmath>

namespace calib::models {

// Small-strain moduli shared by both forms (docs/theory.md 1.2, 1.5).
template <class T> T shear_modulus(const T& a1, const T& a2) { return T(2.0) * (a1 + a2); }
template <class T> T bulk_modulus_from_nu(const T& mu0, const T& nu) {
  return T(2.0) * mu0 * (T(1.0) + nu) / (T(3.0) * (T(1.0) - T(2.0) * nu));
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
};

template <class T> struct MooneyRivlinSplit {
  T C10;  // MPa
  T C01;  // MPa
  T D1;   // 1/MPa, K0 = 2/D1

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

 private:
  static T sqrt_(const T& x) {
    using std::sqrt;
    return sqrt(x);
  }
};

}  // namespace calib::models

// The three homogeneous deformation modes of the Abaqus/LS-DYNA fitting tests and the
// incompressible closed forms of the rubber laws on them (docs/theory.md 1.4):
//   nominal_stress_incompressible  incompressible two-term Mooney-Rivlin, nominal (1st PK) stress
//       in the loading direction:
//         uniaxial    (l, l^-1/2, l^-1/2):  P = 2 (l - l^-2) (C10 + C01/l)
//         equibiaxial (l, l, l^-2):         P = 2 (l - l^-5) (C10 + l^2 C01)
//         planar      (l, 1, 1/l):          P = 2 (l - l^-3) (C10 + C01)
//   incompressible_basis           the same, split into P = C10 phi1 + C01 phi2 (linear in the
//       constants; LS-DYNA's built-in MAT_027 fit is linear least squares on the uniaxial basis).
//   nominal_stress_incompressible_i1i2  any W(I1, I2) from its derivatives W1, W2 at the path's
//       invariants (the general form of the above: P = 2 (l - l^-k) (W1 + l^m W2)).
// Templated on the scalar so that ceres::Jet flows through.
//
// Example:
//   double P = calib::models::nominal_stress_incompressible(calib::models::Mode::uniaxial, 0.5,
//                                                           4.2, 1.5);
#pragma once

#include <stdexcept>
#include <string_view>

namespace calib::models {

enum class Mode { uniaxial, equibiaxial, planar };

inline const char* to_string(Mode m) {
  switch (m) {
    case Mode::uniaxial: return "uniaxial";
    case Mode::equibiaxial: return "equibiaxial";
    case Mode::planar: return "planar";
  }
  return "?";
}

inline bool parse_mode(std::string_view s, Mode& m) {
  if (s == "uniaxial")
    m = Mode::uniaxial;
  else if (s == "equibiaxial" || s == "biaxial")
    m = Mode::equibiaxial;
  else if (s == "planar" || s == "pure_shear" || s == "shear")
    m = Mode::planar;
  else
    return false;
  return true;
}

// Linear basis of the incompressible two-term MR nominal stress: P = c10 phi1 + c01 phi2
// (docs/theory.md 1.4; expand the factored forms above).
template <class T> void incompressible_basis(Mode m, const T& lambda, T& phi1, T& phi2) {
  const T& l = lambda;
  const T l2 = l * l;
  const T l3 = l2 * l;
  switch (m) {
    case Mode::uniaxial:  // 2(l - l^-2)(C10 + C01/l)
      phi1 = T(2.0) * (l - T(1.0) / l2);
      phi2 = T(2.0) * (T(1.0) - T(1.0) / l3);
      return;
    case Mode::equibiaxial:  // 2(l - l^-5)(C10 + l^2 C01)
      phi1 = T(2.0) * (l - T(1.0) / (l3 * l2));
      phi2 = T(2.0) * (l3 - T(1.0) / l3);
      return;
    case Mode::planar:  // 2(l - l^-3)(C10 + C01)
      phi1 = T(2.0) * (l - T(1.0) / l3);
      phi2 = phi1;
      return;
  }
  throw std::invalid_argument("incompressible_basis: unknown mode");
}

template <class T>
T nominal_stress_incompressible(Mode m, const T& c10, const T& c01, const T& lambda) {
  T phi1, phi2;
  incompressible_basis(m, lambda, phi1, phi2);
  return c10 * phi1 + c01 * phi2;
}

// Invariants (I1, I2) of the incompressible path at stretch lambda (docs/theory.md 1.4).
template <class T> void incompressible_invariants(Mode m, const T& l, T& I1, T& I2) {
  const T l2 = l * l;
  switch (m) {
    case Mode::uniaxial:  // (l, l^-1/2, l^-1/2)
      I1 = l2 + T(2.0) / l;
      I2 = T(2.0) * l + T(1.0) / l2;
      return;
    case Mode::equibiaxial:  // (l, l, l^-2)
      I1 = T(2.0) * l2 + T(1.0) / (l2 * l2);
      I2 = l2 * l2 + T(2.0) / l2;
      return;
    case Mode::planar:  // (l, 1, 1/l)
      I1 = l2 + T(1.0) + T(1.0) / l2;
      I2 = I1;
      return;
  }
  throw std::invalid_argument("incompressible_invariants: unknown mode");
}

// Nominal stress of an incompressible W(I1, I2) with W1 = dW/dI1, W2 = dW/dI2 at the path's
// invariants: the basis above with W1, W2 in place of C10, C01 (docs/theory.md 1.4).
template <class T>
T nominal_stress_incompressible_i1i2(Mode m, const T& W1, const T& W2, const T& lambda) {
  return nominal_stress_incompressible(m, W1, W2, lambda);
}

}  // namespace calib::models

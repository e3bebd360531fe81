// Small 3x3 / Voigt helpers shared by the material laws. Templated on the scalar so that
// ceres::Jet flows through every law (automatic derivatives of closed-form fits and tangents).
//
// Voigt order used everywhere in calib: (11, 22, 33, 12, 23, 13); strains in Voigt form carry
// engineering shears (2 E12 ...), stresses carry tensor components.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>

namespace calib::models {

template <class T> using Mat3 = Eigen::Matrix<T, 3, 3>;
template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using Vec6 = Eigen::Matrix<T, 6, 1>;
template <class T> using Mat6 = Eigen::Matrix<T, 6, 6>;

inline constexpr std::array<std::array<int, 2>, 6> kVoigtPairs{
    {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}}};

template <class T> Vec6<T> to_voigt_stress(const Mat3<T>& s) {
  Vec6<T> v;
  for (int k = 0; k < 6; ++k) v[k] = s(kVoigtPairs[k][0], kVoigtPairs[k][1]);
  return v;
}

template <class T> Mat3<T> from_voigt_stress(const Vec6<T>& v) {
  Mat3<T> s;
  for (int k = 0; k < 6; ++k) {
    s(kVoigtPairs[k][0], kVoigtPairs[k][1]) = v[k];
    s(kVoigtPairs[k][1], kVoigtPairs[k][0]) = v[k];
  }
  return s;
}

// Green-Lagrange strain E = (C - I)/2.
template <class T> Mat3<T> green_lagrange(const Mat3<T>& F) {
  return T(0.5) * (F.transpose() * F - Mat3<T>::Identity());
}

// Diagonal deformation gradient of principal stretches.
template <class T> Mat3<T> diag_stretch(const T& l1, const T& l2, const T& l3) {
  Mat3<T> F = Mat3<T>::Zero();
  F(0, 0) = l1;
  F(1, 1) = l2;
  F(2, 2) = l3;
  return F;
}

}  // namespace calib::models

// Material tangent of any law by forward-mode automatic differentiation (ceres::Jet).
//
// D = dS/dE in Voigt form (11,22,33,12,23,13) with engineering shears: column q is the
// derivative of S with respect to the q-th strain component, the perturbation of C being
// dC = 2 dE (normal) and dC_ij = dC_ji = gamma_ij (shear). Exact to round-off, for any law
// whose pk2() is templated on the scalar; used to check closed-form tangents and by the
// static Newton path.
#pragma once

#include "models/tensor.hpp"

#include <ceres/jet.h>

namespace calib::models {

template <template <class> class Law>
Mat6<double> tangent_by_jet(const Law<double>& law, const Mat3<double>& C) {
  using J6 = ceres::Jet<double, 6>;
  const Law<J6> lj = law.template cast<J6>();
  Mat3<J6> Cj = C.cast<J6>();
  for (int q = 0; q < 6; ++q) {
    const int k = kVoigtPairs[q][0], l = kVoigtPairs[q][1];
    if (k == l) {
      Cj(k, k).v[q] += 2.0;
    } else {
      Cj(k, l).v[q] += 1.0;
      Cj(l, k).v[q] += 1.0;
    }
  }
  const Mat3<J6> S = lj.pk2(Cj);
  Mat6<double> D;
  for (int p = 0; p < 6; ++p)
    for (int q = 0; q < 6; ++q) D(p, q) = S(kVoigtPairs[p][0], kVoigtPairs[p][1]).v[q];
  return D;
}

}  // namespace calib::models

// Drucker stability of any registered rubber law (docs/theory.md section 2), the contract's
// route into drucker.hpp: the two Mooney-Rivlin forms use the closed forms of 2.2 (with the
// paper's criterion), any other law the generic route of 2.4 on its incompressible energy,
// given here by one drucker_report_of() overload per law.
//
// Example:
//   auto r = calib::models::drucker_report(calib::models::rubber_law(material));  // r.stable
#pragma once

#include "models/drucker.hpp"
#include "models/rubber_law.hpp"

#include <variant>

namespace calib::models {

// Deviatoric energy of Yeoh on isochoric stretches, W = sum C_i0 (I1 - 3)^i.
struct YeohDeviatoric {
  double c10, c20, c30;
  template <class T> T operator()(const T& l1, const T& l2, const T& l3) const {
    const T x = l1 * l1 + l2 * l2 + l3 * l3 - 3.0;
    return x * (c10 + x * (c20 + x * c30));
  }
};

inline DruckerReport drucker_report_of(const MooneyRivlin027<double>& m, const DruckerWindow& w) {
  return drucker_mooney_rivlin(m.A, m.B, w);
}
inline DruckerReport drucker_report_of(const MooneyRivlinSplit<double>& m, const DruckerWindow& w) {
  return drucker_mooney_rivlin(m.C10, m.C01, w);
}
inline DruckerReport drucker_report_of(const Yeoh<double>& m, const DruckerWindow& w) {
  return drucker_report(YeohDeviatoric{m.C10, m.C20, m.C30}, w);
}

inline DruckerReport drucker_report(const RubberLaw& law, const DruckerWindow& w = {}) {
  return std::visit([&](const auto& m) { return drucker_report_of(m, w); }, law);
}

}  // namespace calib::models

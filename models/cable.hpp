// Tension-only cable law of LS-DYNA *MAT_CABLE_DISCRETE_BEAM (MAT_071) on *SECTION_BEAM
// ELFORM = 6 (docs/theory.md 3.1). The cords of [KM07]: E = 250 MPa, CA = 3 mm^2, no F0, no
// OFFSET.
//
//   L0' = L0 - OFFSET           OFFSET > 0: initial tension; OFFSET < 0: slack length
//   dL  = L - L0'
//   E > 0:  K = E CA / L0'      E < 0:  K = |E| (E is a stiffness, N/mm)
//   F   = max(F0 + K dL, 0)     (no compression; F0 = preload)
//   curve (LCID > 0): F = max(CA sigma(dL/L0'), 0), sigma = engineering stress vs engineering
//   strain, linear between points and along the end segments beyond them; unloading elastic.
//
// Like the rubber laws (models/mooney_rivlin.hpp) the law is a value type templated on the
// scalar, so ceres::Jet flows through force() and energy() and a fit can differentiate a
// cord response with respect to E or CA. The cable has no notion of nodes: calib/fe/cable.hpp
// applies it to two-node elements.
//
// Example:
//   calib::models::CableLaw<double> cord{250.0, 3.0};      // E (MPa), CA (mm^2)
//   double F = cord.force(8.2, 7.906);                     // L, L0 -> N  (= 250*3*(8.2/7.906-1))
//   double W = cord.energy(8.2, 7.906);                    // N mm = mJ   (= F^2 / 2K here)
#pragma once

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace calib::models {

template <class T> struct CableLaw {
  T E;                // MPa (> 0) or stiffness N/mm (< 0), LS-DYNA sign convention
  T area;             // CA, mm^2
  T F0 = T(0.0);      // preload, N
  T offset = T(0.0);  // OFFSET of *SECTION_BEAM, mm
  // Optional LCID curve: engineering strain (-) -> engineering stress (MPa); empty = linear E.
  std::vector<T> curve_strain{};
  std::vector<T> curve_stress{};

  template <class U> CableLaw<U> cast() const {
    CableLaw<U> c{U(E), U(area), U(F0), U(offset), {}, {}};
    for (const T& s : curve_strain) c.curve_strain.push_back(U(s));
    for (const T& s : curve_stress) c.curve_stress.push_back(U(s));
    return c;
  }

  bool tabulated() const { return !curve_strain.empty(); }

  // Throws on a card LS-DYNA would reject or that has no meaning (L0' <= 0, bad curve).
  void validate(const T& L0) const {
    if (!(rest_length(L0) > T(0.0)))
      throw std::invalid_argument("CableLaw: L0 - OFFSET must be > 0");
    if (!(area > T(0.0)) && !(E < T(0.0))) throw std::invalid_argument("CableLaw: CA must be > 0");
    if (curve_strain.size() != curve_stress.size())
      throw std::invalid_argument("CableLaw: curve sizes differ");
    if (tabulated() && curve_strain.size() < 2)
      throw std::invalid_argument("CableLaw: curve needs >= 2 points");
    for (std::size_t i = 1; i < curve_strain.size(); ++i)
      if (!(curve_strain[i] > curve_strain[i - 1]))
        throw std::invalid_argument("CableLaw: curve strain not increasing");
  }

  T rest_length(const T& L0) const { return L0 - offset; }

  // Axial stiffness K of the linear law (docs/theory.md 3.1).
  T stiffness(const T& L0) const { return E > T(0.0) ? E * area / rest_length(L0) : -E; }

  // Largest tangent stiffness the cable can show (sets its stable step, 3.3): K for the linear
  // law, CA/L0' times the steepest positive curve slope for the tabulated one.
  T max_stiffness(const T& L0) const {
    if (!tabulated()) return stiffness(L0);
    T s = T(0.0);
    for (std::size_t i = 1; i < curve_strain.size(); ++i) {
      const T slope =
          (curve_stress[i] - curve_stress[i - 1]) / (curve_strain[i] - curve_strain[i - 1]);
      if (slope > s) s = slope;
    }
    return area * s / rest_length(L0);
  }

  // Engineering stress of the curve at engineering strain eps (end segments extrapolated).
  T curve_sigma(const T& eps) const {
    const std::size_t n = curve_strain.size();
    std::size_t i = 1;
    while (i + 1 < n && eps > curve_strain[i]) ++i;
    const T t = (eps - curve_strain[i - 1]) / (curve_strain[i] - curve_strain[i - 1]);
    return curve_stress[i - 1] + t * (curve_stress[i] - curve_stress[i - 1]);
  }

  // Axial force (N, >= 0) at current length L of a cable of reference length L0.
  T force(const T& L, const T& L0) const {
    const T Lr = rest_length(L0);
    const T F = tabulated() ? area * curve_sigma((L - Lr) / Lr) : F0 + stiffness(L0) * (L - Lr);
    return F > T(0.0) ? F : T(0.0);
  }

  // Strain energy W(L) = integral of F dL from the reference length L0 to L (mJ), so W(L0) = 0
  // and it matches the incremental accumulation 1/2 (F^n + F^(n+1)) dL that a cable set does
  // from the reference state (3.1). For F0 = 0, OFFSET = 0: W = F^2 / 2K in tension, 0 slack.
  T energy(const T& L, const T& L0) const { return primitive(L, L0) - primitive(L0, L0); }

 private:
  // P(L) = integral of F from "far in compression" to L; F = 0 there, so P is finite.
  T primitive(const T& L, const T& L0) const {
    const T Lr = rest_length(L0);
    if (!tabulated()) {
      const T F = F0 + stiffness(L0) * (L - Lr);
      return F > T(0.0) ? F * F / (T(2.0) * stiffness(L0)) : T(0.0);
    }
    // Integrate max(sigma, 0) over eps, segment by segment (each is linear, clip at sigma = 0),
    // then scale by CA L0' (dL = L0' d eps). Segments: (-inf, e1], [e1, e2], ..., [e_{n-1}, +inf)
    // on the extrapolated end lines.
    const T eps = (L - Lr) / Lr;
    const std::size_t n = curve_strain.size();
    T acc = T(0.0);
    for (std::size_t i = 1; i < n; ++i) {
      const T a = curve_strain[i - 1], b = curve_strain[i];
      const T sa = curve_stress[i - 1], sb = curve_stress[i];
      const T slope = (sb - sa) / (b - a);
      // Integration limits on this segment's line: lower end open for the first segment,
      // upper end open for the last one.
      T lo = a, hi = b;
      if (i == 1) {
        // Extrapolated first line is positive only where slope*(e - a) + sa > 0.
        if (slope > T(0.0)) {
          lo = a - sa / slope;
        } else if (!(slope < T(0.0)) && sa > T(0.0)) {
          throw std::invalid_argument("CableLaw: flat positive first segment has unbounded energy");
        } else if (slope < T(0.0)) {
          throw std::invalid_argument("CableLaw: first curve segment must not fall");
        }
      }
      if (i + 1 == n) hi = eps > b ? eps : b;
      if (eps < hi) hi = eps;
      if (!(hi > lo)) continue;
      acc += positive_part_integral(a, sa, slope, lo, hi);
    }
    return area * Lr * acc;
  }

  // Integral over [lo, hi] of max(sa + slope (e - a), 0).
  static T positive_part_integral(const T& a, const T& sa, const T& slope, T lo, T hi) {
    auto s = [&](const T& e) { return sa + slope * (e - a); };
    if (slope > T(0.0) || slope < T(0.0)) {
      const T root = a - sa / slope;  // where the line crosses zero
      if (slope > T(0.0)) {
        if (lo < root) lo = root;
      } else {
        if (hi > root) hi = root;
      }
      if (!(hi > lo)) return T(0.0);
    } else if (!(sa > T(0.0))) {
      return T(0.0);
    }
    return T(0.5) * (s(lo) + s(hi)) * (hi - lo);
  }
};

}  // namespace calib::models

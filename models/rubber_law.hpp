// The open material contract: the one registration of calib's rubber laws. Everything that
// reaches a rubber law (the explicit hex kernel, the static path's tangent, Drucker, the fit's
// parameter table, the card writers, the specimens) goes through this list; the variant, the
// factory from a MaterialSet, the form names read from JSON and the fit's parameter names are
// derived from it.
//
// A rubber law is one class template L<T> (T = double or a ceres::Jet) providing
//   static constexpr std::string_view kName       its name in JSON ("form") and on the CLI
//   static constexpr std::array<LawParameter, N> kParameters
//                                                 its fitted constants (models/material_set.hpp)
//   static L from_material(const MaterialSet&)    the factory
//   template <class U> L<U> cast() const          (Jet <-> double)
//   T energy(C), Mat3<T> pk2(C) (= 2 dW/dC), Mat3<T> cauchy(F)
//   T shear_modulus(), T bulk_modulus()           small-strain moduli (wave speed, time step)
//   T nominal_incompressible(Mode, T lambda)      closed form of the incompressible limit
//   struct Kernel                                 plain-double form for the explicit hex kernel:
//       explicit Kernel(const L<double>&); double K, G;
//       static constexpr bool kNeedsThetaM23;    the kernel puts theta^(-2/3) into e[0]
//       void element(double theta, double e[3]) const;     element constants from theta
//       void pk2(const double Cbar[6], const double e[3], double S[6]) const;
//   struct Tangent                                plain-double form for the static path:
//       explicit Tangent(const L<double>&);
//       void eval(const double b[6], double theta, double tau[6], voigt::Tangent& c) const;
//                                                 Kirchhoff stress, spatial tangent at F_bar
// and is checked by the tests of tests/models/laws_test.cpp (stress = energy gradient, kernel
// = pk2, tangent = Jet derivative). Drucker stability reaches it through
// rubber_drucker.hpp (closed forms for Mooney-Rivlin, the generic route on the law's
// deviatoric energy for any other: a new law adds its drucker_report_of() there).
//
// Rate dependence is not a law of this list: the Prony terms of models/prony.hpp relax the
// isochoric part DEV S of any split law's stress (split, yeoh), in the hex kernel
// (calib/fe/hex8_kernel.hpp stress_pieces_viscous) and at the material point
// (viscoelastic_point.hpp), so a new split law gets them without further code.
//
// Adding a law: write models/<law>.hpp, add it to RubberLaws below and its drucker_report_of()
// to rubber_drucker.hpp, and give the card writers (calib/io/lsdyna_cards.cpp, abaqus_cards.cpp,
// radioss_cards.cpp) its cards. Nothing else changes: the fit definition's "material.form", the
// parameter table's rows, calib simulate / fit / export and the FE engine follow from here.
//
// Example:
//   calib::models::MaterialSet m;           // form mat027, Table 1 constants
//   calib::models::RubberLaw law = calib::models::rubber_law(m);
//   auto form = calib::models::parse_rubber_form("yeoh");   // std::optional<RubberForm>
#pragma once

#include "models/material_set.hpp"
#include "models/mooney_rivlin.hpp"
#include "models/yeoh.hpp"

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace calib::models {

template <template <class> class... Laws> struct LawList {
  template <class T> using Variant = std::variant<Laws<T>...>;
};

// The registration: every rubber law, in RubberForm index order.
using RubberLaws = LawList<MooneyRivlin027, MooneyRivlinSplit, Yeoh>;

using RubberLaw = RubberLaws::Variant<double>;
inline constexpr std::size_t kRubberLawCount = std::variant_size_v<RubberLaw>;
template <std::size_t I> using RubberLawAt = std::variant_alternative_t<I, RubberLaw>;

// fn(std::integral_constant<std::size_t, I>) for every registered law.
template <class Fn> constexpr void for_each_rubber_law(Fn&& fn) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (fn(std::integral_constant<std::size_t, I>{}), ...);
  }
  (std::make_index_sequence<kRubberLawCount>{});
}

template <class Law> constexpr RubberForm rubber_form_of() {
  std::size_t index = kRubberLawCount;
  for_each_rubber_law([&](auto i) {
    if (std::is_same_v<RubberLawAt<i>, Law>) index = i;
  });
  return RubberForm{index};
}
static_assert(rubber_form_of<MooneyRivlin027<double>>() == RubberForm::mat027);
static_assert(rubber_form_of<MooneyRivlinSplit<double>>() == RubberForm::split);

inline const char* to_string(RubberForm f) {
  const char* name = "?";
  for_each_rubber_law([&](auto i) {
    if (f.index == i) name = RubberLawAt<i>::kName.data();
  });
  return name;
}

inline std::optional<RubberForm> parse_rubber_form(std::string_view name) {
  std::optional<RubberForm> f;
  for_each_rubber_law([&](auto i) {
    if (name == RubberLawAt<i>::kName) f = RubberForm{i};
  });
  return f;
}

// "\"mat027\", \"split\" or \"yeoh\"" for error messages.
inline std::string rubber_form_names() {
  std::string s;
  for_each_rubber_law([&](auto i) {
    if (i > 0) s += i + 1 == kRubberLawCount ? " or " : ", ";
    s += '"' + std::string(RubberLawAt<i>::kName) + '"';
  });
  return s;
}

// The law of a material set (its form, its constants). Throws std::invalid_argument for a
// form index outside the list.
inline RubberLaw rubber_law(const MaterialSet& m) {
  std::optional<RubberLaw> law;
  for_each_rubber_law([&](auto i) {
    if (m.form.index == i) law = RubberLawAt<i>::from_material(m);
  });
  if (!law) throw std::invalid_argument("rubber_law: unknown rubber form");
  return *law;
}

// Small-strain shear modulus of a material set's rubber law (wave speeds, ramp times).
inline double rubber_shear_modulus(const MaterialSet& m) {
  return std::visit([](const auto& law) { return law.shear_modulus(); }, rubber_law(m));
}

// The fit's parameter rows of a form's law (first) ...
inline std::vector<LawParameter> rubber_parameters(RubberForm f) {
  std::vector<LawParameter> out;
  for_each_rubber_law([&](auto i) {
    if (f.index == i)
      for (const auto& p : RubberLawAt<i>::kParameters) out.push_back(p);
  });
  return out;
}

// ... and of all laws, each name once, in list order (a name means one field in every law).
inline std::vector<LawParameter> all_rubber_parameters() {
  std::vector<LawParameter> out;
  for_each_rubber_law([&](auto i) {
    for (const auto& p : RubberLawAt<i>::kParameters) {
      bool seen = false;
      for (const auto& q : out) seen = seen || std::string_view(q.name) == p.name;
      if (!seen) out.push_back(p);
    }
  });
  return out;
}

}  // namespace calib::models

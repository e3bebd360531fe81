// See card_set.hpp.
#include "calib/io/card_set.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "models/prony.hpp"
#include "models/rubber_law.hpp"

namespace calib::io {
namespace {

void check_finite(double v, const char* what) {
  if (!std::isfinite(v))
    throw std::invalid_argument(fmt::format("card export: {} is not finite", what));
}
void check_positive(double v, const char* what) {
  check_finite(v, what);
  if (!(v > 0))
    throw std::invalid_argument(fmt::format("card export: {} must be > 0 (got {})", what, v));
}

void validate_cords(const CardSet& s) {
  check_positive(s.tyre.cord_E, "cord_E");
  check_positive(s.tyre.cord_area, "cord_area");
  check_finite(s.tyre.cord_nu, "cord_nu");
  if (s.cord_element_length) check_positive(*s.cord_element_length, "cord_element_length");
}

void validate_plate(const models::J2Material& p) {
  check_positive(p.E, "plate E");
  check_positive(p.rho, "plate rho");
  check_finite(p.nu, "plate nu");
  const auto& h = p.hardening;
  if (h.stress.empty() || h.stress.size() != h.plastic_strain.size())
    throw std::invalid_argument(
        "card export: plate hardening table needs equal, non-empty stress and plastic-strain "
        "columns");
  if (h.plastic_strain.front() != 0.0)
    throw std::invalid_argument(
        "card export: plate hardening table must start at plastic strain 0 (initial yield)");
  for (std::size_t i = 0; i < h.stress.size(); ++i) {
    check_finite(h.stress[i], "hardening stress");
    check_finite(h.plastic_strain[i], "hardening plastic strain");
    if (i > 0 && !(h.plastic_strain[i] > h.plastic_strain[i - 1]))
      throw std::invalid_argument("card export: plate plastic strains must increase strictly");
  }
}

}  // namespace

void validate_rubber_density(const CardSet& s) {
  check_positive(s.rubber_density, "rubber_density");
  if (s.volume_fraction) {
    check_finite(*s.volume_fraction, "volume_fraction");
    if (!(*s.volume_fraction >= 0.0))
      throw std::invalid_argument("card export: volume_fraction must be >= 0");
    const double rho = s.tyre.reduced_density(*s.volume_fraction);
    if (std::abs(s.rubber_density - rho) > 1e-12 * rho)
      throw std::invalid_argument(
          fmt::format("card export: rubber_density {} is not rho0/(1+r) = {} for the stated r = {}",
                      s.rubber_density, rho, *s.volume_fraction));
  }
}

void validate_rubber_constants(const CardSet& s) {
  check_finite(s.tyre.A1, "A1");
  check_finite(s.tyre.A2, "A2");
  check_finite(s.tyre.nu, "nu");
  if (!(s.tyre.nu > -1.0 && s.tyre.nu < 0.5))
    throw std::invalid_argument("card export: rubber nu must be in (-1, 0.5)");
  if (is_yeoh(s)) {
    check_finite(s.tyre.C20, "C20");
    check_finite(s.tyre.C30, "C30");
  }
  if (const auto e = models::prony_error(s.tyre)) throw std::invalid_argument("card export: " + *e);
}

bool is_yeoh(const CardSet& s) {
  return s.tyre.form == models::rubber_form_of<models::Yeoh<double>>();
}

void validate_shear_modulus(const CardSet& s) {
  if (is_yeoh(s)) {
    if (!(s.tyre.A1 > 0))
      throw std::invalid_argument("card export: Yeoh C10 must be > 0 (shear modulus 2 C10)");
  } else if (!(s.tyre.A1 + s.tyre.A2 > 0))
    throw std::invalid_argument("card export: A1 + A2 must be > 0 (shear modulus 2(A1+A2))");
}

void validate_card_set(const CardSet& s) {
  validate_rubber_density(s);
  if (s.cords) check_positive(s.cord_density, "cord_density");
  validate_rubber_constants(s);
  validate_shear_modulus(s);
  if (s.cords) validate_cords(s);
  if (s.plate) validate_plate(*s.plate);
}

std::string density_note(const CardSet& s, const char* what) {
  if (!s.volume_fraction)
    return fmt::format(
        "{} as used by the model ({} g/mm^3; reduced rho0/(1+r) where the caller chose so, "
        "docs/theory.md 3.5)",
        what, s.rubber_density);
  return fmt::format(
      "{} = rho0/(1+r) = {} / (1 + {:.6f}) = {:.6g} g/mm^3 ([KM07] section 3: rubber and cords "
      "overlap, "
      "both at this density), r = V_cords/V_rubber of {}; on another mesh use rho0/(1+r) with its "
      "own r",
      what, s.tyre.rho0, *s.volume_fraction, s.rubber_density,
      s.volume_fraction_source.empty() ? std::string("the caller's mesh")
                                       : s.volume_fraction_source);
}

}  // namespace calib::io

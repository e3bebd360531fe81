// What calib's material-card writers export (calib/io/lsdyna_cards.hpp, abaqus_cards.hpp,
// radioss_cards.hpp): the fitted material with its densities and ids, the checks every writer
// makes on it, and the density note every file carries.
//
// Reduced densities (rho0 / (1 + r), docs/theory.md 3.5) and the cable length behind VOL are
// the caller's choice (calib fit and calib export take them from calib::fit::card_cords(): the
// tension_x specimen); CardSet takes the densities the model uses, and with volume_fraction set
// every file's comments state RO = rho0/(1+r), the r and where it comes from.
#pragma once

#include <optional>
#include <string>

#include "models/material_set.hpp"

namespace calib::io {

struct CardIds {
  int rubber_mid = 1;
  int cord_mid = 2;
  int cord_secid = 2;
  int plate_mid = 3;
  int plate_lcss = 3;    // *DEFINE_CURVE id, used only when the table exceeds 8 points
  int radioss_unit = 1;  // /UNIT id the OpenRadioss /MAT/LAW42 refers to
  std::string rubber_name = "RUBBER";  // Abaqus material names
  std::string cord_name = "CORD";
  std::string plate_name = "PLATE";
};

struct CardSet {
  models::MaterialSet tyre;     // A1, A2, nu, cord E and area (cord_nu for Abaqus *ELASTIC)
  double rubber_density = 0.0;  // g/mm^3 as used by the model (reduced, docs/theory.md 3.5)
  double cord_density = 0.0;    // g/mm^3 (the paper: equal to the rubber's)
  std::optional<models::J2Material> plate;
  std::string title = "calib";
  // Mean initial length of the cable elements (mm). *SECTION_BEAM VOL = CA * L0 so that
  // LS-DYNA's lumped cable mass rho*VOL equals calib's rho*CA*L0 (docs/theory.md 3.2, open
  // point 10.5); over n cables rho*n*VOL = rho*CA*sum(L0) exactly. Unknown (nullopt): VOL is
  // written 0 and a comment says the cord mass is missing.
  std::optional<double> cord_element_length;
  std::string cord_length_source;  // the mesh L0 is of ("" = not stated)
  // The r = V_fibres / V_rubber behind the densities (rubber_density = tyre.rho0 / (1 + r) is
  // checked) and the mesh it is of: stated in every file's comments. nullopt: the densities are
  // written as given, with a comment saying they are the model's.
  std::optional<double> volume_fraction;
  std::string volume_fraction_source;
  // false: rubber only (`calib export --no-cords`): no cable material, section or CORD
  // material is written and the cord values are not checked.
  bool cords = true;
  CardIds ids;
};

// The checks of a CardSet; a failure is a programming error of the caller, not user input
// (std::invalid_argument "card export: ...").
// Everything a writer of all materials needs: densities > 0 (the rubber's = rho0/(1+r) when r
// is given), finite constants, nu in (-1, 0.5), a shear modulus > 0, cords and plate table
// shape.
void validate_card_set(const CardSet& s);
// The rubber's density: > 0 and, with volume_fraction, equal to rho0/(1+r) to 1e-12.
void validate_rubber_density(const CardSet& s);
// A1, A2 and nu finite, nu in (-1, 0.5); for the Yeoh law also C20, C30 finite; the Prony
// terms admissible (models::prony_error).
void validate_rubber_constants(const CardSet& s);
// Shear modulus > 0: A1 + A2 > 0 (2(A1 + A2)) for Mooney-Rivlin, C10 = A1 > 0 (2 C10) for Yeoh.
void validate_shear_modulus(const CardSet& s);
// The rubber is the Yeoh law (models/yeoh.hpp): C10 = A1, C20, C30 instead of A1, A2.
bool is_yeoh(const CardSet& s);

// The density note of every file: `what` = rho0/(1+r) with r and its source, or "as given".
std::string density_note(const CardSet& s, const char* what);

}  // namespace calib::io

// Material-card export (LS-DYNA keyword, Abaqus/CalculiX .inp, OpenRadioss /MAT/LAW42) and strict
// read-back.
//
// What is written (docs/theory.md section 8; field order and widths from the OpenRadioss
// LS-DYNA cfg files named there):
//   .k   *KEYWORD
//        *MAT_MOONEY-RIVLIN_RUBBER        MID RO PR A B REF / SGL SW ST LCID      [mat_027.cfg]
//        *MAT_CABLE_DISCRETE_BEAM         MID RO E LCID F0 TMAXF0 TRAMP IREAD     [R7.1
//        mat_071.cfg] *SECTION_BEAM (ELFORM 6)         SECID ELFORM SHRF QR CST SCOOR NSM /
//                                         VOL INER CID CA OFFSET RRCON SRCON TRCON [SectBeam.cfg]
//        *MAT_PIECEWISE_LINEAR_PLASTICITY MID RO E PR SIGY ETAN FAIL TDEL / C P LCSS LCSR VP /
//                                         EPS1..8 / ES1..8                         [mat_024.cfg]
//        *DEFINE_CURVE (only when the hardening table has more than 8 points; LCSS points at it)
//        *END
//   .inp *MATERIAL, NAME=RUBBER  *DENSITY  *HYPERELASTIC, MOONEY-RIVLIN  C10, C01, D1
//        *MATERIAL, NAME=CORD    *DENSITY  *ELASTIC  E, nu   (+ note: no *NO COMPRESSION in
//        CalculiX) *MATERIAL, NAME=PLATE   *DENSITY  *ELASTIC  *PLASTIC  stress, plastic strain per
//        line
// Every file starts with a comment stating the unit system ("$ units: mm-ms-g-N-MPa-mJ" /
// "** units: ..."), since neither format carries units (models/units.hpp).
//
// Fixed-width fields: 10 characters, right-justified (20 for *DEFINE_CURVE points). Reals are
// written by format_real(), which picks, among fixed and scientific spellings that fit the
// width, the one closest to the value (ties: the shorter), so nothing is lost that the width
// could have kept. What 10 characters can keep: positive reals in [1e-3, 1e9) at least 7
// significant digits; positive reals with a one-digit exponent (1e-9..1e-4, 1e9..) 6 digits
// ("6.50925e-4"); negative ones one fewer. The values calib writes (moduli O(0.1..1e5) MPa,
// densities O(1e-4..1e-2) g/mm^3, areas, strains) are therefore kept to a relative 5e-6 or
// better (densities) and 5e-8 (moduli in fixed notation).
//
// Reduced densities (rho0 / (1 + r), docs/theory.md 3.5) and the cable length behind VOL are
// the caller's choice (calib fit and calib export take them from calib::fit::card_cords(): the
// tension_x specimen); CardSet takes the densities the model uses, and with volume_fraction set
// every file's comments state RO = rho0/(1+r), the r and where it comes from.
//
// Example
//   calib::io::CardSet s{.tyre = fitted, .rubber_density = rho, .cord_density = rho,
//                        .plate = calib::models::paper_plate_material(), .title = "table1"};
//   calib::io::write_file_atomically("out/tyre.k", calib::io::lsdyna_keyword(s));
//   auto back = calib::io::parse_lsdyna_keyword(calib::io::lsdyna_keyword(s), "out/tyre.k");
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "calib/io/error.hpp"
#include "models/material_set.hpp"

namespace calib::io {

// ---------------------------------------------------------------------------------------------
// Fixed-width number fields.

// `v` right-justified in exactly `width` characters, as close to v as the width allows.
// Throws std::invalid_argument for NaN/inf or if no spelling fits (only for width < 7 or so).
std::string format_real(double v, int width = 10);
// Integer right-justified in `width`; throws std::invalid_argument if it does not fit.
std::string format_int(long long v, int width = 10);

// ---------------------------------------------------------------------------------------------
// What to export.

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

// ---------------------------------------------------------------------------------------------
// The LS-DYNA cards as numbers: what lsdyna_keyword() writes and parse_lsdyna_keyword() reads.
// Defaults are LS-DYNA's defaults for a blank field.

struct Mat027 {  // *MAT_MOONEY-RIVLIN_RUBBER
  int mid = 0;
  double ro = 0, pr = 0, a = 0, b = 0, ref = 0;
  double sgl = 0, sw = 0, st = 0;
  int lcid = 0;
};
// *MAT_HYPERELASTIC_RUBBER (MAT_077_H) with N = 0 (constants given, no curve fit), NV = 0 and
// no viscoelastic cards: W = sum C_pq (I1bar-3)^p (I2bar-3)^q + K/2 (J-1)^2, K from PR and
// G0 = 2 (C10 + C01) (LS-DYNA Keyword User's Manual, *MAT_077_H). calib writes the Yeoh law
// (models/yeoh.hpp) as C10, C20, C30 with C01 = C11 = C02 = 0.
struct Mat077H {
  int mid = 0;
  double ro = 0, pr = 0;
  int n = 0, nv = 0;
  double g = 0, sigf = 0, ref = 0;
  double c10 = 0, c01 = 0, c11 = 0, c20 = 0, c02 = 0, c30 = 0, therml = 0;
};
struct Mat071 {  // *MAT_CABLE_DISCRETE_BEAM
  int mid = 0;
  double ro = 0, e = 0;
  int lcid = 0;
  double f0 = 0, tmaxf0 = 0, tramp = 0;
  int iread = 0;
};
struct SectionBeam {  // *SECTION_BEAM, ELFORM 6 (discrete beam / cable)
  int secid = 0, elform = 6;
  double shrf = 1.0, qr = 2.0, cst = 0, scoor = 0, nsm = 0;
  double vol = 0, iner = 0;
  int cid = 0;
  double ca = 0, offset = 0;
  int rrcon = 0, srcon = 0, trcon = 0;
};
struct Mat024 {  // *MAT_PIECEWISE_LINEAR_PLASTICITY
  int mid = 0;
  double ro = 0, e = 0, pr = 0, sigy = 0, etan = 0;
  std::optional<double> fail, tdel;  // blank = no failure (LS-DYNA default 1e21) / no deletion
  double c = 0, p = 0;
  int lcss = 0, lcsr = 0;
  double vp = 0;
  std::vector<double> eps, es;  // up to 8 pairs, used when lcss == 0
};
struct DefineCurve {  // *DEFINE_CURVE
  int lcid = 0, sidr = 0;
  double sfa = 1.0, sfo = 1.0, offa = 0, offo = 0;
  int dattyp = 0;
  std::vector<std::pair<double, double>> points;  // (abscissa, ordinate)
};
struct LsDynaDeck {
  std::string units;                  // from the "$ units:" comment ("" if none)
  std::vector<std::string> comments;  // all '$' comment lines, without the '$'
  std::optional<Mat027> rubber;
  std::optional<Mat077H> rubber_yeoh;  // instead of `rubber` for the Yeoh law
  std::optional<Mat071> cord;
  std::optional<SectionBeam> cord_section;
  std::optional<Mat024> plate;
  std::vector<DefineCurve> curves;
};

// The numbers for a CardSet (validates: densities > 0, finite values, table shape).
LsDynaDeck lsdyna_deck(const CardSet& s);
// Writes a deck (fixed 10-column fields); `notes` become '$' comment lines after the units line.
std::string write_lsdyna_keyword(const LsDynaDeck& d, const std::vector<std::string>& notes = {});
// = write_lsdyna_keyword(lsdyna_deck(s), notes about title, forms and VOL).
std::string lsdyna_keyword(const CardSet& s);

// Reads a keyword deck of the cards above. Strict: fields must sit in their 10-column slots
// (20 for curve points) and be right-justified, integer fields must be integers, no tabs, no
// free-format (comma) lines, no line over 80 columns, no keyword this reader does not know, the
// right number of cards per keyword. Throws InputError(bad_card) naming line, card and field.
LsDynaDeck parse_lsdyna_keyword(std::string_view text, const std::string& path = "<keyword>");

// ---------------------------------------------------------------------------------------------
// Abaqus / CalculiX.

struct AbaqusMaterial {
  std::string name;
  std::optional<double> density;
  std::optional<std::array<double, 3>> mooney_rivlin;  // C10, C01, D1
  std::optional<std::array<double, 4>> yeoh;           // C10, C20, C30, D1 (*HYPERELASTIC, YEOH)
  std::optional<std::pair<double, double>> elastic;    // E, nu
  std::vector<std::pair<double, double>> plastic;      // (yield stress, plastic strain)
  std::vector<std::string> notes;                      // '**' lines written before *MATERIAL
};
struct AbaqusDeck {
  std::string units;
  std::vector<AbaqusMaterial> materials;
};

AbaqusDeck abaqus_deck(const CardSet& s);
std::string write_abaqus_inp(const AbaqusDeck& d, const std::vector<std::string>& notes = {});
std::string abaqus_inp(const CardSet& s);
// Reads *MATERIAL blocks with *DENSITY, *HYPERELASTIC (MOONEY-RIVLIN, POLYNOMIAL N=1 or YEOH),
// *ELASTIC, *PLASTIC. Strict on value counts per line; InputError(bad_card) otherwise.
AbaqusDeck parse_abaqus_inp(std::string_view text, const std::string& path = "<inp>");

// ---------------------------------------------------------------------------------------------
// OpenRadioss (Radioss block format): the rubber as /MAT/LAW42 (OGDEN), with /UNIT.
//
// Source: OpenRadioss Reference Guide, Starter input, "/MAT/LAW42 (OGDEN)" (Block Format
// Keyword) and "/UNIT"; field widths as read by the 2025 starter (hm_cfg_files/config/CFG/
// radioss2025/MAT/matl42_Ogden.cfg, FORMAT(radioss2025)):
//   /MAT/LAW42/mat_ID/unit_ID
//   mat_title                                                      (100 characters)
//   RHO_I                                                          20
//   Nu(20) sigma_cut(20) [unused](10) fct_IDblk(10) Fscale_blk(20) M(10) Iform(10)
//   mu_1 .. mu_5                                                   5 x 20
//   mu_6 .. mu_10                                                  blank card (required)
//   alpha_1 .. alpha_5                                             5 x 20
//   alpha_6 .. alpha_10                                            blank card (required)
//   /UNIT/unit_ID, title, then MUNIT LUNIT TUNIT as 3 x 20-character strings.
// Radioss data lines are 100 columns; '#' lines are comments.
// Law: W = sum_p mu_p/alpha_p (l1^ap + l2^ap + l3^ap - 3) on the isochoric stretches, plus a
// bulk term with K = (sum_p mu_p alpha_p)(1 + nu) / (3(1 - 2nu)); the starter computes K from
// Nu (a blank or zero Nu means 0.495) and needs sum_p mu_p alpha_p > 0.
// Mooney-Rivlin in Ogden form (docs/theory.md 1.4; same incompressible response):
//   mu_1 = 2 C10, alpha_1 = 2, mu_2 = -2 C01, alpha_2 = -2,
// so sum mu_p alpha_p = 4 (C10 + C01) = 2 mu0 and K = 2 mu0 (1 + nu) / (3 (1 - 2 nu)), the same
// initial bulk modulus as the Abaqus split form's 2 / D1 (docs/theory.md 1.5).
// Use (Reference Guide "#include", "/UNIT"): the file is a Starter include of whole blocks, read
// by the line "#include <file>" of a block-format deck (Runname_0000.rad) after its /BEGIN.
// /MAT/LAW42/mat_ID/unit_ID with /UNIT/unit_ID (g, mm, ms) lets the starter convert the material
// to the deck's /BEGIN input units; ids from CardIds (rubber_mid, radioss_unit), radioss_unit 0
// = no /UNIT, the deck's input units must then be g mm ms. The same layout is read by the 2025
// and the 140 input versions (matl42_Ogden.cfg FORMAT(radioss140): blank cards where 2025 reads
// mu_6..10 / alpha_6..10, i.e. zeros). Cords and plate are not written in block format: a
// block-format deck cannot include the LS-DYNA .k (OpenRadioss reads a keyword deck as a whole
// model, `starter -i model.k`), so a keyword-format model takes the .k cards instead of this file.

struct RadiossUnit {  // /UNIT
  int id = 0;
  std::string title;
  std::string mass, length, time;  // "g", "mm", "ms"
};
struct RadiossLaw42 {           // /MAT/LAW42
  int mat_id = 0, unit_id = 0;  // unit_id 0 = none on the header line
  std::string title;
  double rho = 0;
  double nu = 0, sigma_cut = 0;  // 0 = blank = starter default (0.495 / no cut-off)
  int fct_id_blk = 0;
  double fscale_blk = 0;
  int m = 0, iform = 0;
  std::array<double, 10> mu{}, alpha{};
};
struct RadiossDeck {
  std::string units;                  // from the "# units:" comment ("" if none)
  std::vector<std::string> comments;  // all '#' lines, without the '#'
  std::optional<RadiossUnit> unit;
  std::optional<RadiossLaw42> rubber;
};

RadiossDeck radioss_deck(const CardSet& s);
std::string write_radioss(const RadiossDeck& d, const std::vector<std::string>& notes = {});
// The include file `calib export` writes (<name>_openradioss.inc): notes (how to include it, the
// ids, the density's r), /UNIT (unless ids.radioss_unit is 0), /MAT/LAW42.
std::string radioss_inc(const CardSet& s);
// Strict reader of what write_radioss writes: fields in their slots and right-justified, no
// tabs, lines <= 100 columns, the blank mu_6..10 / alpha_6..10 cards present, only /UNIT and
// /MAT/LAW42 (M = 0: no Prony cards). Throws InputError(bad_card) naming line, card and field.
RadiossDeck parse_radioss(std::string_view text, const std::string& path = "<rad>");

}  // namespace calib::io

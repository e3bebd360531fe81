// OpenRadioss (Radioss block format) material cards: the rubber as /MAT/LAW42 (OGDEN) with its
// /UNIT, what `calib export` writes as <name>_openradioss.inc, and the strict reader of it.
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
//   G_1 .. G_M, then tau_1 .. tau_M                                 if M > 0: 5 x 20 a card
//   /UNIT/unit_ID, title, then MUNIT LUNIT TUNIT as 3 x 20-character strings.
// Radioss data lines are 100 columns; '#' lines are comments. Fields are written and read by
// calib/io/fixed_format.hpp.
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
//
// Example
//   calib::io::write_file_atomically("out/tyre_openradioss.inc", calib::io::radioss_inc(s));
//   auto back = calib::io::parse_radioss(calib::io::radioss_inc(s), "out/tyre_openradioss.inc");
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "calib/io/card_set.hpp"
#include "calib/io/error.hpp"

namespace calib::io {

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
  int m = 0, iform = 0;  // m = number of Prony terms (prony_g.size())
  std::array<double, 10> mu{}, alpha{};
  // Prony terms (M > 0): shear moduli G_i (MPa) and relaxation times tau_i (ms), each list on
  // its own card(s), five 20-column fields a card (matl42_Ogden.cfg CELL_LIST(ORDER,"%20lg")).
  std::vector<double> prony_g, prony_tau;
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
// /MAT/LAW42 (M = 0..5: one card of G_i and one of tau_i). Throws InputError(bad_card) naming line,
// card and field.
RadiossDeck parse_radioss(std::string_view text, const std::string& path = "<rad>");

}  // namespace calib::io

// LS-DYNA keyword material cards: what `calib export` writes as <name>.k and the strict reader
// of them (also the material part of the runnable decks, decks/decks.hpp).
//
// What is written (docs/theory.md section 8; field order and widths from the OpenRadioss
// LS-DYNA cfg files named there, calib/io/lsdyna_cards.cpp):
//   *KEYWORD
//   *MAT_MOONEY-RIVLIN_RUBBER        MID RO PR A B REF / SGL SW ST LCID      [mat_027.cfg]
//   or, for the Yeoh law and for a split law with Prony terms,
//   *MAT_HYPERELASTIC_RUBBER         MID RO PR N NV G SIGF REF /
//                                    C10 C01 C11 C20 C02 C30 THERML /
//                                    GI BETAI (one card per Prony term)       [manual, MAT_077_H]
//   *MAT_CABLE_DISCRETE_BEAM         MID RO E LCID F0 TMAXF0 TRAMP IREAD     [R7.1 mat_071.cfg]
//   *SECTION_BEAM (ELFORM 6)         SECID ELFORM SHRF QR CST SCOOR NSM /
//                                    VOL INER CID CA OFFSET RRCON SRCON TRCON [SectBeam.cfg]
//   *MAT_PIECEWISE_LINEAR_PLASTICITY MID RO E PR SIGY ETAN FAIL TDEL / C P LCSS LCSR VP /
//                                    EPS1..8 / ES1..8                         [mat_024.cfg]
//   *DEFINE_CURVE (only when the hardening table has more than 8 points; LCSS points at it)
//   *END
// The file starts with "$ units: mm-ms-g-N-MPa-mJ" (models/units.hpp). Fields are 10
// characters, right-justified (20 for *DEFINE_CURVE points), written by calib/io/
// fixed_format.hpp.
//
// Example
//   calib::io::CardSet s{.tyre = fitted, .rubber_density = rho, .cord_density = rho,
//                        .plate = calib::models::paper_plate_material(), .title = "table1"};
//   calib::io::write_file_atomically("out/tyre.k", calib::io::lsdyna_keyword(s));
//   auto back = calib::io::parse_lsdyna_keyword(calib::io::lsdyna_keyword(s), "out/tyre.k");
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "calib/io/card_set.hpp"
#include "calib/io/error.hpp"
#include "calib/io/fixed_format.hpp"

namespace calib::io {

// The LS-DYNA cards as numbers: what lsdyna_keyword() writes and parse_lsdyna_keyword() reads.
// Defaults are LS-DYNA's defaults for a blank field.

struct Mat027 {  // *MAT_MOONEY-RIVLIN_RUBBER
  int mid = 0;
  double ro = 0, pr = 0, a = 0, b = 0, ref = 0;
  double sgl = 0, sw = 0, st = 0;
  int lcid = 0;
};
// *MAT_HYPERELASTIC_RUBBER (MAT_077_H) with N = 0 (constants given, no curve fit), NV = 0:
// W = sum C_pq (I1bar-3)^p (I2bar-3)^q + K/2 (J-1)^2, K from PR and G0 = 2 (C10 + C01) (LS-DYNA
// Keyword User's Manual, *MAT_077_H). calib writes the Yeoh law (models/yeoh.hpp) as C10, C20,
// C30 with C01 = C11 = C02 = 0, and a split law with Prony terms (models/prony.hpp) as its
// long-term constants with one viscoelastic card GI, BETAI per term (calib/io/rubber_cards.hpp):
// the manual's viscous stress is a convolution of the relaxation function
// g(t) = sum GI exp(-BETAI t) added to the hyperelastic stress.
struct Mat077H {
  int mid = 0;
  double ro = 0, pr = 0;
  int n = 0, nv = 0;
  double g = 0, sigf = 0, ref = 0;
  double c10 = 0, c01 = 0, c11 = 0, c20 = 0, c02 = 0, c30 = 0, therml = 0;
  std::vector<std::pair<double, double>> visco;  // (GI MPa, BETAI 1/ms), GJ = SIGFJ = VFLAG = 0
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
  std::optional<Mat077H> rubber_yeoh;  // instead of `rubber`: Yeoh law or Prony terms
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

}  // namespace calib::io

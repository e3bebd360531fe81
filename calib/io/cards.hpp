// Material-card export and strict read-back, for every solver calib writes: include this for
// all of them, or the one solver's header.
//   calib/io/lsdyna_cards.hpp   LS-DYNA keyword .k (MAT_027 or MAT_077_H, MAT_071 + SECTION_BEAM,
//                               MAT_024)
//   calib/io/abaqus_cards.hpp   Abaqus / CalculiX .inp (*HYPERELASTIC, *VISCOELASTIC, *ELASTIC,
//                               *PLASTIC)
//   calib/io/radioss_cards.hpp  OpenRadioss block format (/MAT/LAW42 with /UNIT, Prony terms)
// What they share:
//   calib/io/card_set.hpp       what is exported (CardSet, CardIds), its checks, the density note
//   calib/io/rubber_cards.hpp   Prony terms as long-term cards, the rubber read back from each
//   calib/io/fixed_format.hpp   fixed-column fields (format_real, format_int, layouts, reader)
//   calib/io/inp_number.hpp     reals on free-format .inp data lines
//   calib/io/deck_text.hpp      line limits and wrapped comments of the file being written
// Every file starts with a comment stating the unit system ("$ units: mm-ms-g-N-MPa-mJ" /
// "** units: ..." / "# units: ..."), since no format carries units (models/units.hpp);
// docs/theory.md section 8 says what is written and why.
//
// Example
//   calib::io::CardSet s{.tyre = fitted, .rubber_density = rho, .cord_density = rho,
//                        .plate = calib::models::paper_plate_material(), .title = "table1"};
//   calib::io::write_file_atomically("out/tyre.k", calib::io::lsdyna_keyword(s));
//   auto back = calib::io::parse_lsdyna_keyword(calib::io::lsdyna_keyword(s), "out/tyre.k");
#pragma once

#include "calib/io/abaqus_cards.hpp"
#include "calib/io/card_set.hpp"
#include "calib/io/fixed_format.hpp"
#include "calib/io/lsdyna_cards.hpp"
#include "calib/io/radioss_cards.hpp"
#include "calib/io/rubber_cards.hpp"

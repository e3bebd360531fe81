// Abaqus / CalculiX material cards: what `calib export` writes as <name>_abaqus.inp and the
// strict reader of them.
//
// What is written (docs/theory.md section 8):
//   *MATERIAL, NAME=RUBBER  *DENSITY  *HYPERELASTIC, MOONEY-RIVLIN  C10, C01, D1
//                                     (Yeoh law: *HYPERELASTIC, YEOH  C10, C20, C30, D1, 0, 0)
//                           with Prony terms (models/prony.hpp) also
//                           *VISCOELASTIC, TIME=PRONY  g_i, k_i = 0, tau_i (ms) per line, the
//                           Abaqus convention calib's law has (instantaneous constants above)
//   *MATERIAL, NAME=CORD    *DENSITY  *ELASTIC  E, nu   (+ note: no *NO COMPRESSION in CalculiX)
//   *MATERIAL, NAME=PLATE   *DENSITY  *ELASTIC  *PLASTIC  stress, plastic strain per line
// The file starts with "** units: mm-ms-g-N-MPa-mJ" (models/units.hpp); reals are spelled by
// calib/io/inp_number.hpp (shortest exact text, with a decimal point).
//
// Example
//   calib::io::write_file_atomically("out/tyre_abaqus.inp", calib::io::abaqus_inp(s));
//   auto back = calib::io::parse_abaqus_inp(calib::io::abaqus_inp(s), "out/tyre_abaqus.inp");
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "calib/io/card_set.hpp"
#include "calib/io/error.hpp"

namespace calib::io {

// D2 and D3 of a *HYPERELASTIC, YEOH data line for a law without the (J-1)^4 and (J-1)^6 terms
// (models/yeoh.hpp has (J-1)^2 / D1 only). Abaqus reads D2 = D3 = 0 as "no term", CalculiX 2.20
// does not: it replaces a zero D by a finite value of its own, which stiffens the volume
// (docs/theory.md 1.8; tests/decks/calculix_homogeneous_test.cpp). 1e30 makes 1/D2 = 1e-30 in
// both codes.
inline constexpr double kYeohNoHigherVolumetric = 1e30;

struct AbaqusMaterial {
  std::string name;
  std::optional<double> density;
  std::optional<std::array<double, 3>> mooney_rivlin;  // C10, C01, D1
  std::optional<std::array<double, 4>> yeoh;           // C10, C20, C30, D1 (*HYPERELASTIC, YEOH)
  std::optional<std::pair<double, double>> elastic;    // E, nu
  std::vector<std::pair<double, double>> plastic;      // (yield stress, plastic strain)
  // *VISCOELASTIC, TIME=PRONY rows (g_i, k_i, tau_i): shear and bulk fractions of the
  // instantaneous moduli, relaxation time in the file's time unit (ms).
  std::vector<std::array<double, 3>> viscoelastic;
  std::vector<std::string> notes;  // '**' lines written before *MATERIAL
};
struct AbaqusDeck {
  std::string units;
  std::vector<AbaqusMaterial> materials;
};

AbaqusDeck abaqus_deck(const CardSet& s);
std::string write_abaqus_inp(const AbaqusDeck& d, const std::vector<std::string>& notes = {});
std::string abaqus_inp(const CardSet& s);
// Reads *MATERIAL blocks with *DENSITY, *HYPERELASTIC (MOONEY-RIVLIN, POLYNOMIAL N=1 or YEOH),
// *VISCOELASTIC (TIME=PRONY, 3 values a line), *ELASTIC, *PLASTIC. Strict on value counts per line;
// InputError(bad_card) otherwise.
AbaqusDeck parse_abaqus_inp(std::string_view text, const std::string& path = "<inp>");

}  // namespace calib::io

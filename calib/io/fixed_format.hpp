// Fixed-column card fields, the one writer and reader of the LS-DYNA keyword cards and the
// OpenRadioss block-format cards (calib/io/lsdyna_cards.hpp, calib/io/radioss_cards.hpp) and of
// the runnable decks (decks/decks.hpp): every value right-justified in a field of a given
// width, a blank field meaning the solver's default.
//
// Reals are written by format_real(), which picks, among fixed and scientific spellings that
// fit the width, the one closest to the value (ties: the shorter), so nothing is lost that the
// width could have kept. What 10 characters can keep: positive reals in [1e-3, 1e9) at least 7
// significant digits; positive reals with a one-digit exponent (1e-9..1e-4, 1e9..) 6 digits
// ("6.50925e-4"); negative ones one fewer. The values calib writes (moduli O(0.1..1e5) MPa,
// densities O(1e-4..1e-2) g/mm^3, areas, strains) are therefore kept to a relative 5e-6 or
// better (densities) and 5e-8 (moduli in fixed notation).
//
// A card is written either field by field (FixedCard: widths per call) or from a layout, the
// named fields of a card as the solver's manual lists them (FixedLayout), which also gives the
// comment line of field names above the card and the strict reader below.
//
// Example
//   calib::io::FixedCard c;
//   c.i(1).r(6.834e-4).r(0.495);           // "         1  6.834e-4     0.495"
//   constexpr calib::io::FixedField mat[] = {{"MID", true, 10}, {"RO", false, 10}};
//   calib::io::names_line(mat, '$');       // "$      MID        RO"
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace calib::io {

// `v` right-justified in exactly `width` characters, as close to v as the width allows.
// Throws std::invalid_argument for NaN/inf or if no spelling fits (only for width < 7 or so).
std::string format_real(double v, int width = 10);
// Integer right-justified in `width`; throws std::invalid_argument if it does not fit.
std::string format_int(long long v, int width = 10);

// A card built field by field; str() drops the trailing blanks (blank fields at the end of a
// card are the same as absent ones).
class FixedCard {
 public:
  FixedCard& i(long long v, int width = 10);
  FixedCard& r(double v, int width = 10);
  FixedCard& blank(int width = 10);
  std::string str() const;

 private:
  std::string text_;
};

// One field of a card layout: its name in the manual, whether it holds an integer (an ID or a
// flag; a real there is a programming error), and its width in columns.
struct FixedField {
  const char* name;
  bool integer;
  int width;
};
using FixedLayout = std::span<const FixedField>;

// A value to write into a layout's field: a real, an integer (also allowed in a real field:
// "0" reads as 0.0) or blank (the solver's default).
struct FieldValue {
  enum Kind { real, integer, blank } kind;
  double r = 0;
  long long i = 0;
};
inline FieldValue R(double v) { return {FieldValue::real, v, 0}; }
inline FieldValue I(long long v) { return {FieldValue::integer, 0, v}; }
inline FieldValue Blank() { return {FieldValue::blank, 0, 0}; }
inline FieldValue R(const std::optional<double>& v) { return v ? R(*v) : Blank(); }

// The layout's field names right-justified in their fields, `mark` (the format's comment
// character) in column 1: "$      MID       RHO ...".
std::string names_line(FixedLayout layout, char mark);
// The card of `values` (one per field) in `layout`, trailing blanks dropped. Throws
// std::logic_error if the count differs or a real goes into an integer field.
std::string layout_card(FixedLayout layout, const std::vector<FieldValue>& values);

// How strict a reader is beyond the fields themselves.
struct FixedReadRules {
  const char* tab_message;    // the error for a tab character in the card
  const char* comma_message;  // the error for a comma (free format); nullptr: not checked
};

// Reads one card of `layout` from `text` (the line without its line end): blank fields are
// nullopt, integers are returned as doubles. Strict: no tab, no text beyond the last field,
// every value right-justified in its slot with no embedded blank, integer fields integers,
// real fields finite numbers. Throws InputError(path, line, "<where> field k 'NAME' (columns
// a-b)", bad_card, ...).
std::vector<std::optional<double>> read_fixed_card(const std::string& path, std::size_t line,
                                                   const std::string& where,
                                                   const std::string& text, FixedLayout layout,
                                                   const FixedReadRules& rules);

// One card line as read, with its 1-based line number (the readers of lsdyna_cards.hpp and
// radioss_cards.hpp group them under their keyword).
struct RawCard {
  std::size_t line;
  std::string text;
};

// A read field, or the solver's default for a blank one.
inline double value_or(const std::optional<double>& v, double d) { return v ? *v : d; }
inline int int_or(const std::optional<double>& v, int d) { return v ? int(*v) : d; }

}  // namespace calib::io

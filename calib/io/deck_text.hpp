// The text of a material-card file being written (calib/io/lsdyna_cards.hpp, abaqus_cards.hpp,
// radioss_cards.hpp): lines no longer than the format allows, checked as they are added, and
// comments under the format's comment prefix ("$ ", "** ", "# ") wrapped at blanks, starting
// with the unit system (models/units.hpp), since none of the formats carries units.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace calib::io {

// `s` as lines of at most `max` characters, split at blanks (a word longer than `max` is cut);
// line ends inside `s` count as blanks.
std::vector<std::string> wrap(std::string s, std::size_t max);

class DeckText {
 public:
  // too_long: the std::invalid_argument message for a line over `limit` (0 = unchecked);
  // comments are wrapped so that prefix + text fit `comment_columns`.
  DeckText(std::string too_long, std::size_t limit, std::string prefix,
           std::size_t comment_columns);
  void line(const std::string& s);
  void comment(const std::string& note);
  // "<prefix>units: <units or models::units::kSystemName>", then the notes as comments.
  void header(const std::string& units, const std::vector<std::string>& notes);
  std::string& text() { return text_; }

 private:
  std::string too_long_;
  std::size_t limit_;
  std::string prefix_;
  std::size_t comment_columns_;
  std::string text_;
};

}  // namespace calib::io

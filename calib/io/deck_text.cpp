// See deck_text.hpp.
#include "calib/io/deck_text.hpp"

#include <algorithm>
#include <stdexcept>
#include <string_view>

#include "calib/io/text.hpp"
#include "models/units.hpp"

namespace calib::io {

std::vector<std::string> wrap(std::string s, std::size_t max) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  std::vector<std::string> out;
  std::string_view rest = trim(s);
  while (rest.size() > max) {
    std::size_t k = rest.rfind(' ', max);
    if (k == std::string_view::npos || k == 0) k = max;
    out.emplace_back(trim(rest.substr(0, k)));
    rest = trim(rest.substr(k));
  }
  if (!rest.empty()) out.emplace_back(rest);
  return out;
}

DeckText::DeckText(std::string too_long, std::size_t limit, std::string prefix,
                   std::size_t comment_columns)
    : too_long_(std::move(too_long)),
      limit_(limit),
      prefix_(std::move(prefix)),
      comment_columns_(comment_columns) {}

void DeckText::line(const std::string& s) {
  if (limit_ > 0 && s.size() > limit_) throw std::invalid_argument(too_long_);
  text_ += s + "\n";
}

void DeckText::comment(const std::string& note) {
  for (const auto& w : wrap(note, comment_columns_ - prefix_.size())) line(prefix_ + w);
}

void DeckText::header(const std::string& units, const std::vector<std::string>& notes) {
  line(prefix_ + "units: " + (units.empty() ? std::string(units::kSystemName) : units));
  for (const auto& n : notes) comment(n);
}

}  // namespace calib::io

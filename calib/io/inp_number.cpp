// See inp_number.hpp.
#include "calib/io/inp_number.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace calib::io {

std::string inp_number(double v, int significant_digits) {
  if (!std::isfinite(v)) throw std::invalid_argument("inp_number: value is not finite");
  if (significant_digits < 0)
    throw std::invalid_argument("inp_number: significant_digits must be >= 0");
  if (v == 0.0) return "0.";  // also -0
  char buf[64];
  std::string s;
  if (significant_digits == 0) {
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.assign(buf, r.ptr);
  } else {
    std::snprintf(buf, sizeof buf, "%.*g", significant_digits, v);
    s = buf;
  }
  if (s.find('.') == std::string::npos) {
    const auto e = s.find('e');
    if (e == std::string::npos)
      s += ".";
    else
      s.insert(e, ".");
  }
  return s;
}

}  // namespace calib::io

// A number as the fit's messages, flags and progress lines print it: six significant digits in
// the ostream's default (shortest of fixed and scientific) form, "0.0049", "1.5e-05".
#pragma once

#include <sstream>
#include <string>

namespace calib::fit {

inline std::string fmt_num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace calib::fit
